#pragma once

// Recording a suite score into a manifest's `benchmarks` block, touching nothing else.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace rsim::eval {

// Returns `manifest_text` with the top-level `benchmarks:` block rewritten so that it maps
// `suite_id` to `score` (other entries kept, sorted by key). Every byte outside that block,
// comments included, is unchanged. An absent block is appended at the end. Throws rsim::Error if
// the block cannot be located unambiguously (e.g. a multi-line flow mapping).
std::string WithBenchmark(const std::string& manifest_text, const std::string& suite_id,
                          double score);

// Replaces `path` with `content` by temp file + fsync + atomic rename: a crash leaves the old
// file or the complete new one, never a torn file. Throws rsim::Error.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

// Reads a whole file. Throws rsim::Error if it cannot be read.
std::string ReadFile(const std::filesystem::path& path);

// The --record write stage: `result` (a suite result) into <manifest's
// folder>/eval/<suite_id>.json, then the manifest's benchmarks block (suite_id ->
// result.summary.score), each atomically and in that order: a crash in between leaves the old
// manifest beside a new, complete record, never a score without its record. The edited manifest is
// validated (suite ids from `suites_dir`) before it replaces the old one. Returns the eval JSON's
// path. Throws rsim::Error on an I/O failure, rsim::InputError if the edited manifest would not
// validate (nothing of it written).
std::filesystem::path RecordResult(const std::filesystem::path& manifest_file,
                                   const std::filesystem::path& suites_dir,
                                   const std::string& suite_id, const nlohmann::json& result);

}  // namespace rsim::eval
