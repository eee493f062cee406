#include "eval/fault_injection.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace rsim::eval {
namespace {

std::atomic<long> g_steps{0};
std::atomic<long> g_abort_at{0};
std::atomic<std::size_t> g_chunk{4096};
std::once_flag g_env_once;

long EnvLong(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return 0;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 0) {
    // A typo in a test switch must not silently test nothing.
    std::fprintf(stderr, "rsim: %s: not a whole number >= 0; got '%s'\n", name, text);
    std::_Exit(2);
  }
  return value;
}

void ReadEnvironment() {
  std::call_once(g_env_once, [] {
    g_abort_at = EnvLong("RSIM_FAULT_ABORT_AT");
    if (const long chunk = EnvLong("RSIM_FAULT_CHUNK_BYTES"); chunk > 0) {
      g_chunk = static_cast<std::size_t>(chunk);
    }
  });
}

}  // namespace

void WriteStep(std::string_view what) {
  ReadEnvironment();
  const long step = g_steps.fetch_add(1, std::memory_order_relaxed) + 1;
  const long abort_at = g_abort_at.load(std::memory_order_relaxed);
  if (abort_at == 0 || step != abort_at) return;
  // Only async-signal-safe calls from here: this stands in for a crash.
  char message[256];
  const int n = std::snprintf(message, sizeof(message),
                              "rsim: fault injection: stopping at write step %ld (before %.*s)\n",
                              step, static_cast<int>(what.size()), what.data());
  if (n > 0) {
    // snprintf returns the untruncated length; a long `what` (a path) must not read past.
    const std::size_t length = std::min(static_cast<std::size_t>(n), sizeof(message) - 1);
    const ssize_t ignored = ::write(STDERR_FILENO, message, length);
    (void)ignored;
  }
  ::_exit(kExitFaultInjected);
}

long WriteStepsSoFar() { return g_steps.load(std::memory_order_relaxed); }

std::size_t WriteChunkBytes() {
  ReadEnvironment();
  return g_chunk.load(std::memory_order_relaxed);
}

void SetFaultInjection(long n, std::size_t chunk_bytes) {
  ReadEnvironment();
  g_abort_at = n > 0 ? g_steps.load() + n : 0;
  if (chunk_bytes > 0) g_chunk = chunk_bytes;
}

bool PerturbActions() {
  static const bool perturb = [] {
    const char* text = std::getenv("RSIM_FAULT_PERTURB_ACTIONS");
    return text != nullptr && std::string_view(text) == "1";
  }();
  return perturb;
}

int FailingShard() {
  static const int shard = [] {
    const char* text = std::getenv("RSIM_FAULT_FAIL_SHARD");
    return text != nullptr && *text != '\0' ? std::atoi(text) : -1;
  }();
  return shard;
}

}  // namespace rsim::eval
