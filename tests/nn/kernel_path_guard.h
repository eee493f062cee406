#pragma once

// Puts back, when a test ends however it ends, the kernel path the test found. A test that runs
// its case on each of SupportedKernelPaths() and stops at a failed ASSERT halfway would otherwise
// leave the path it last set for whatever runs next in the process.

#include "nn/kernel_path.h"

namespace rsim::testing {

class KernelPathGuard {
 public:
  KernelPathGuard() : before_(nn::ActiveKernelPath()) {}
  ~KernelPathGuard() { nn::SetKernelPath(before_); }
  KernelPathGuard(const KernelPathGuard&) = delete;
  KernelPathGuard& operator=(const KernelPathGuard&) = delete;

 private:
  nn::KernelPath before_;
};

}  // namespace rsim::testing
