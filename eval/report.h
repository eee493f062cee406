#pragma once

// Step 3 of `rsim eval` (plan → execute → report): the results JSON
// (eval/schema/run_result.schema.json), the console summary, and shards merged back into the
// single run's result. Write-back into the skill is eval/writeback.h.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/execute.h"
#include "eval/plan.h"

namespace rsim::eval {

// The results file of an executed plan: protocol, latency limits, provenance (the hashes the
// plan took, the GL renderer, the resumed count), every finished episode and the aggregates.
// Throws rsim::Error if the skill's manifest cannot be read again for its hash.
nlohmann::json SuiteResult(const EvalPlan& plan, const Execution& run, const EvalOptions& options);

// "suite ...: skill with policy, N episodes on J worker(s) in T s", one line per task with its
// success rate and Wilson interval, the score and where `result_file` is; for a partial result,
// how to continue.
void PrintSuiteSummary(std::ostream& out, const nlohmann::json& result,
                       const std::filesystem::path& result_file);

// `rsim merge OUT IN...`: shard results of one suite run into exactly the single run's result.
// Throws rsim::InputError naming the shard (and `sources[i]`, where shard i was read from) and
// the field when shards are partial, disagree (suite, skill, policy, embodiment, scene or suite
// hashes, the model files' and manifest's hashes, the code: git revision, executor and physics
// fingerprints, kernel path, MuJoCo version), or are not 0..N-1 of one N (a duplicated shard
// names both inputs, a missing one its K/N).
nlohmann::json MergeShards(const std::vector<nlohmann::json>& shards,
                           const std::vector<std::string>& sources = {});

}  // namespace rsim::eval
