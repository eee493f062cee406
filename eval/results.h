#pragma once

// Run results as JSON (eval/schema/run_result.schema.json): per-episode records, aggregates and
// provenance. One format for `rsim run --json`, `rsim eval` (results/runs/... and the recorded
// rskills/<skill>/eval/<suite>.json), shards, and `rsim merge`.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/rollout.h"

namespace rsim::eval {

// One finished episode of a task.
struct EpisodeRecord {
  std::string task;
  int index = 0;  // episode index within its task; seed = base_seed + index
  EpisodeResult result;
};

// The q-quantile (0..1) of `values` with linear interpolation between order statistics; 0 for
// none.
double Percentile(std::vector<double> values, double q);

nlohmann::json EpisodeToJson(const EpisodeRecord& record);
// Throws rsim::InputError naming `file` and the field when a record is malformed.
EpisodeRecord EpisodeFromJson(const nlohmann::json& j, const std::string& file);

// The latency limits a run applied (recorded in every result): the budget, the factors, the
// resulting violation and hard limits for a first and a later call.
nlohmann::json LatencyToJson(const LatencyLimits& limits);

// Success rate, Wilson interval, rewards, latencies over `episodes` (one task or all).
nlohmann::json Aggregate(const std::vector<EpisodeRecord>& episodes, double wall_s);

// Per-task aggregates and the suite score: the mean over tasks of the per-task aggregate named
// `score_metric` (one of manifest::SuiteScoreMetrics(), a suite's `score`), also recorded in the
// summary as "score_metric".
nlohmann::json SuiteAggregates(const std::vector<EpisodeRecord>& episodes,
                               const std::vector<std::string>& tasks, double wall_s,
                               const std::string& score_metric = "success_rate");

// sha256 of a file's bytes, lowercase hex. Throws rsim::Error if it cannot be read.
std::string Sha256File(const std::filesystem::path& file);
// sha256 of `bytes`, lowercase hex.
std::string Sha256Hex(std::string_view bytes);

// Provenance shared by every results file: rsim version and git revision, MuJoCo version, the
// kernel path (nn/kernel_path.h), the behavioural fingerprints of the executor and the physics
// (nn/executor_fingerprint.h, sim/physics_fingerprint.h), the machine, the command, the time.
nlohmann::json BaseProvenance(const std::string& command);

// Writes `j` to `path` by temp file + fsync + atomic rename. Throws rsim::Error.
void WriteJsonAtomically(const std::filesystem::path& path, const nlohmann::json& j);

// Reads a results file. Throws rsim::InputError with the file named if it is not valid JSON.
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

}  // namespace rsim::eval
