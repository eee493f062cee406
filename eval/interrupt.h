#pragma once

// SIGINT for long commands (`rsim eval`, `rsim run`): while an InterruptScope lives, the first
// SIGINT only raises a flag, which the rollout loop checks every control step; the command then
// writes what it finished, marked partial, and exits kExitInterrupted. A second SIGINT kills the
// process as usual (the handler is one-shot), for a policy call that never returns.

#include <atomic>

namespace rsim::eval {

inline constexpr int kExitInterrupted = 130;  // 128 + SIGINT, the shell's convention

class InterruptScope {
 public:
  // Clears the flag and installs the handler; the destructor restores the previous one.
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  // Set once SIGINT arrived inside a scope.
  static const std::atomic<bool>& flag();
};

}  // namespace rsim::eval
