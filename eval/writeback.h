#pragma once

// Recording a suite score into a manifest's `benchmarks` block, touching nothing else.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "manifest/manifest.h"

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

// The same into the directory `dir_fd` under `name` (a plain name): the temporary file is
// created there exclusively (never through a link) and renamed over `name`. `shown` is the path
// messages name.
void WriteFileAtomicallyAt(int dir_fd, const std::string& name, const std::string& content,
                           const std::filesystem::path& shown);

// Reads a whole file. Throws rsim::Error if it cannot be read.
std::string ReadFile(const std::filesystem::path& path);

// The --record write stage: `result` (a suite result) into <manifest's
// folder>/eval/<suite_id>.json, then the manifest's benchmarks block (suite_id ->
// result.summary.score), each atomically and in that order: a crash in between leaves the old
// manifest beside a new, complete record, never a score without its record. The edited manifest
// is validated (with `context`: suite ids, embodiments) before it replaces the old one. Every
// path read or written resolves inside the skill folder with links followed
// (core/confined_folder.h).
// Returns the eval JSON's path. Throws rsim::Error on an I/O failure, rsim::InputError if the
// edited manifest would not validate, or a path read or written leads outside the skill folder
// (nothing written).
std::filesystem::path RecordResult(const std::filesystem::path& manifest_file,
                                   manifest::ManifestContext context, const std::string& suite_id,
                                   const nlohmann::json& result);

// Checks, before an evaluation that will --record starts, that RecordResult could write: the
// manifest reads inside the skill folder and neither destination leads out of it. Writes nothing.
// Throws rsim::InputError naming the path and where it points.
void CheckRecordable(const std::filesystem::path& manifest_file, const std::string& suite_id);

// The suites recorded for the skill whose manifest is `manifest_file` (the stems of
// <folder>/eval/*.json), sorted; empty when it has no eval/ folder. Throws rsim::InputError when
// eval/ leads outside the skill folder.
std::vector<std::string> RecordedSuites(const std::filesystem::path& manifest_file);

// The recorded result of `suite_id` (<folder>/eval/<suite_id>.json), read inside the skill folder
// with links followed, or nullopt when there is none. Throws rsim::InputError when the file leads
// outside the skill folder or is not valid JSON.
std::optional<nlohmann::json> ReadRecord(const std::filesystem::path& manifest_file,
                                         const std::string& suite_id);

}  // namespace rsim::eval
