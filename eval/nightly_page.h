#pragma once

// The pages `rsim nightly` writes: summary.json (for machines and the next night's trend),
// summary.md (for a chat or a ticket) and index.html (for a person): a header naming the date,
// revision, machine and renderer; one row per (skill, suite) with its score, the interval its
// metric calls for, n, the verdict as a coloured badge and a one-line reason; a drill-down per
// suite (outcomes, latency percentiles, videos of failed episodes first, every episode); and a
// trend chart per suite across the earlier nightlies with their interval bands. The HTML is one
// self-contained file with no script and no network access.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/gate.h"

namespace rsim::eval {

// One (skill, suite) of the night.
struct NightlyRun {
  std::string skill, suite;
  // rsim eval's result JSON; null when the suite did not run (`problem` says why).
  nlohmann::json result;
  std::string problem;                  // e.g. "does not fit: ..."; empty when it ran
  std::optional<SuiteVerdict> verdict;  // absent: no recorded baseline
  struct Video {
    int index = 0;           // the episode's index in its task
    std::string task, path;  // path below the nightly folder
    bool failed = false;
  };
  std::vector<Video> videos;

  bool failed() const;  // did not run, or the verdict is not a pass
};

struct NightlyHeader {
  std::string date;      // UTC date the night started, YYYY-MM-DD
  std::string revision;  // rsim's git revision
  std::string machine;   // "CPU model, N hardware threads, hostname"
  std::string renderer;  // the GL renderer of the first suite run, else the --renderer choice
  double wall_s = 0;
  std::string command_line;
};

// A score and its 95 % interval as the suite's metric calls for: the Wilson interval of the
// success rate, or for avg_max_reward the normal interval of the mean of per-episode max rewards
// (mean +- 1.96 s / sqrt(n), clipped to [0, 1]).
struct ScoreInterval {
  double score = 0, low = 0, high = 0;
  std::string metric;    // "success rate" | "average max reward"
  std::string interval;  // "Wilson 95%" | "normal 95% of the mean"
};
ScoreInterval ScoreIntervalOf(const nlohmann::json& result);

// Numbers for people: "354 s", "4.2 s", "0.71", "0.71 (0.64-0.78)".
std::string FormatSeconds(double seconds);
std::string FormatScore(double score);

// The HTML page; `history` holds the earlier nights' summary.json files, oldest first, each with
// its label (the date it ran, or its folder's name for nights written before summaries had one).
std::string NightlyHtml(const NightlyHeader& header, const std::vector<NightlyRun>& runs,
                        const std::vector<std::pair<std::string, nlohmann::json>>& history);

// Writes summary.json, summary.md and index.html into `dir`; the trend charts read the
// summary.json of every sibling folder of `dir` (earlier nights). Throws rsim::Error when a file
// cannot be written.
void WriteNightlyPages(const std::filesystem::path& dir, const NightlyHeader& header,
                       const std::vector<NightlyRun>& runs);

}  // namespace rsim::eval
