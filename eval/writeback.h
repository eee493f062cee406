#pragma once

// Recording a suite score into a manifest's `benchmarks` block, touching nothing else.

#include <filesystem>
#include <string>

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

std::string ReadFile(const std::filesystem::path& path);

}  // namespace rsim::eval
