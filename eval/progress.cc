#include "eval/progress.h"

#include <unistd.h>

#include <iomanip>

namespace rsim::eval {

Progress::Progress(std::ostream& err, int total, bool bar, std::string label)
    : err_(err),
      total_(total),
      bar_(bar && isatty(STDERR_FILENO)),
      label_(label.empty() ? label : label + ": "),
      start_(std::chrono::steady_clock::now()) {}

void Progress::Done(const EpisodeRecord& record) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  successes_ += record.result.success;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = done_ > 0 ? elapsed / done_ * (total_ - done_) : 0;
  if (bar_) {
    const int width = 30;
    const int filled = total_ > 0 ? width * done_ / total_ : width;
    err_ << "\r" << label_ << "[" << std::string(filled, '#') << std::string(width - filled, '.')
         << "] " << done_ << "/" << total_ << " episodes, " << successes_ << " successes, ETA "
         << std::fixed << std::setprecision(0) << eta << " s   " << std::defaultfloat << std::flush;
    if (done_ == total_) err_ << '\n';
  } else {
    err_ << label_ << "episode " << done_ << "/" << total_ << ": " << record.task << " #"
         << record.index << " seed " << record.result.seed << " "
         << (record.result.success ? "success" : "failure") << " ("
         << OutcomeName(record.result.outcome) << "), ETA " << std::fixed << std::setprecision(0)
         << eta << " s" << std::defaultfloat << '\n';
  }
}

}  // namespace rsim::eval
