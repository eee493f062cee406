#include "nn/kernel_path.h"

#include <atomic>
#include <cstdlib>

#include "core/error.h"
#include "core/strings.h"

namespace rsim::nn {
namespace {

constexpr std::string_view kNames[] = {"scalar", "avx2", "avx512"};

bool CpuHas(KernelPath path) {
  switch (path) {
    case KernelPath::kScalar:
      return true;
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    case KernelPath::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case KernelPath::kAvx512:
      return CpuHas(KernelPath::kAvx2) && __builtin_cpu_supports("avx512f");
#else
    default:
      return false;
#endif
  }
  return false;
}

KernelPath DefaultPath() {
  if (CpuHas(KernelPath::kAvx512)) return KernelPath::kAvx512;
  return CpuHas(KernelPath::kAvx2) ? KernelPath::kAvx2 : KernelPath::kScalar;
}

std::atomic<KernelPath>& Active() {
  static std::atomic<KernelPath> active{DefaultPath()};
  return active;
}

}  // namespace

std::string_view KernelPathName(KernelPath path) { return kNames[static_cast<int>(path)]; }

std::optional<KernelPath> ParseKernelPath(std::string_view name) {
  for (int i = 0; i < 3; ++i) {
    if (name == kNames[i]) return static_cast<KernelPath>(i);
  }
  return std::nullopt;
}

std::vector<KernelPath> SupportedKernelPaths() {
  std::vector<KernelPath> paths;
  for (KernelPath p : {KernelPath::kScalar, KernelPath::kAvx2, KernelPath::kAvx512}) {
    if (CpuHas(p)) paths.push_back(p);
  }
  return paths;
}

bool KernelPathSupported(KernelPath path) { return CpuHas(path); }

std::string OfferedKernelPaths() {
  std::string list;
  for (KernelPath p : SupportedKernelPaths()) {
    list += (list.empty() ? "" : ", ") + std::string(KernelPathName(p));
  }
  return list;
}

KernelPath BitsOf(KernelPath path) {
  return path == KernelPath::kAvx512 ? KernelPath::kAvx2 : path;
}

KernelPath ActiveKernelPath() { return Active().load(std::memory_order_relaxed); }

void SetKernelPath(KernelPath path) {
  if (!CpuHas(path)) {
    throw Error("kernel path " + std::string(KernelPathName(path)) +
                " is not available on this CPU; it offers " + OfferedKernelPaths());
  }
  Active().store(path, std::memory_order_relaxed);
}

KernelPath ApplyKernelPathFromEnvironment() {
  const char* value = std::getenv("RSIM_ISA");
  if (value == nullptr || *value == '\0') return ActiveKernelPath();
  const std::optional<KernelPath> path = ParseKernelPath(value);
  if (!path) {
    const std::vector<std::string> all(std::begin(kNames), std::end(kNames));
    const std::string hint = DidYouMean(value, all);
    throw Error("RSIM_ISA='" + std::string(value) + "' is not a kernel path; expected " +
                JoinChoices(all) + (hint.empty() ? "" : "; " + hint));
  }
  try {
    SetKernelPath(*path);
  } catch (const Error& e) {
    throw Error(std::string("RSIM_ISA: ") + e.what());
  }
  return *path;
}

}  // namespace rsim::nn
