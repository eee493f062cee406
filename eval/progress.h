#pragma once

// Progress of a run on stderr: a bar with an ETA on a terminal, a plain line per episode
// otherwise (a log, CI, a nightly's captured output).

#include <chrono>
#include <mutex>
#include <ostream>
#include <string>

#include "eval/results.h"

namespace rsim::eval {

class Progress {
 public:
  // `total` episodes to come; `label` prefixes every line (e.g. the skill and suite of a
  // nightly row), empty for none. A bar only when `bar` and stderr is a terminal.
  Progress(std::ostream& err, int total, bool bar, std::string label = {});
  // One more episode finished. Thread-safe.
  void Done(const EpisodeRecord& record);

 private:
  std::ostream& err_;
  const int total_;
  const bool bar_;
  const std::string label_;
  const std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  int done_ = 0;
  int successes_ = 0;
};

}  // namespace rsim::eval
