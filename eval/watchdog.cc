#include "eval/watchdog.h"

namespace rsim::eval {

Watchdog::Watchdog(int slots, std::chrono::milliseconds margin, Fire fire,
                   std::chrono::milliseconds poll)
    : slots_storage_(new CallWatch[static_cast<std::size_t>(slots)]),
      slots_(slots_storage_.get(), static_cast<std::size_t>(slots)),
      margin_(margin),
      poll_(poll),
      fire_(std::move(fire)),
      thread_([this] { Loop(); }) {}

Watchdog::~Watchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Watchdog::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::int64_t margin_ns = std::chrono::nanoseconds(margin_).count();
  while (!stopping_ && !fired_) {
    wake_.wait_for(lock, poll_, [this] { return stopping_; });
    if (stopping_) break;
    const std::int64_t now = SteadyNowNs();
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      const std::int64_t deadline = slots_[i].deadline_ns.load(std::memory_order_acquire);
      if (deadline == 0 || now <= deadline + margin_ns) continue;
      fired_ = true;
      const auto running = std::chrono::duration_cast<std::chrono::milliseconds>(
          std::chrono::nanoseconds(now - slots_[i].started_ns.load(std::memory_order_relaxed)));
      lock.unlock();  // `fire` may take its time (or never return)
      fire_(static_cast<int>(i), running);
      return;
    }
  }
}

}  // namespace rsim::eval
