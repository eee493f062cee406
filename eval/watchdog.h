#pragma once

// A watchdog for policy calls that never return. Each worker announces its call in flight in a
// CallWatch slot (EpisodeRunner does it); a thread polls the slots and, when a call is still
// running `margin` after its deadline (the hard limit of LatencyLimits), calls `fire` once. A
// hung call cannot be cancelled from outside its thread, so `rsim eval`'s `fire` flushes the
// journal and ends the process with kExitWatchdog; `--resume` continues from the journal.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "eval/rollout.h"

namespace rsim::eval {

inline constexpr int kExitWatchdog = 5;
// How long past its hard limit a call may run before the watchdog stops `rsim eval` / `rsim run`.
inline constexpr int kWatchdogMarginMs = 2000;

class Watchdog {
 public:
  // `fire(slot, overdue)` runs on the watchdog thread, at most once; `overdue` is how long the
  // call has been running. Throws std::system_error if the thread cannot start.
  using Fire = std::function<void(int slot, std::chrono::milliseconds running)>;
  Watchdog(int slots, std::chrono::milliseconds margin, Fire fire,
           std::chrono::milliseconds poll = std::chrono::milliseconds(50));
  ~Watchdog();  // stops the thread
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  CallWatch* slot(int i) { return &slots_[static_cast<std::size_t>(i)]; }
  bool fired() const { return fired_.load(); }

 private:
  void Loop();

  std::unique_ptr<CallWatch[]> slots_storage_;
  std::span<CallWatch> slots_;
  const std::chrono::milliseconds margin_, poll_;
  Fire fire_;
  std::atomic<bool> fired_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace rsim::eval
