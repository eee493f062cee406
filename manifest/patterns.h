#pragma once

// String formats of the rSkill format as ECMAScript regular expressions, shared by the C++
// validator (std::regex, ECMAScript grammar) and the exported JSON Schema (`pattern`).

namespace rsim::manifest::patterns {

// owner/repo: owner starts with a letter or digit; both use letters, digits, '.', '_', '-'.
inline constexpr const char* kHubId = "^[A-Za-z0-9][A-Za-z0-9._-]*/[A-Za-z0-9._-]+$";
inline constexpr const char* kHubIdText = "an owner/repo id such as OpenRAL/rskill-act-aloha";

inline constexpr const char* kSemVer =
    "^[0-9]+\\.[0-9]+\\.[0-9]+(-[0-9A-Za-z.-]+)?(\\+[0-9A-Za-z.-]+)?$";
inline constexpr const char* kSemVerText = "a SemVer version MAJOR.MINOR.PATCH[-pre][+build]";

// hf://owner/repo[@rev] with no sub-path, or local://relative/path inside the skill folder.
inline constexpr const char* kWeightsUri =
    "^(hf://[A-Za-z0-9][A-Za-z0-9._-]*/[A-Za-z0-9._-]+(@[A-Za-z0-9._-]+)?|"
    "local://(?!/)(?!(.*/)?\\.\\.(/|$))[A-Za-z0-9._/-]+)$";
inline constexpr const char* kWeightsUriText =
    "hf://owner/repo[@rev] or local://path inside the skill folder";

inline constexpr const char* kDatasetUri =
    "^hf://[A-Za-z0-9][A-Za-z0-9._-]*/[A-Za-z0-9._-]+(@[A-Za-z0-9._-]+)?$";
inline constexpr const char* kDatasetUriText = "hf://owner/repo[@rev]";

inline constexpr const char* kHttpUrl = "^https?://\\S+$";
inline constexpr const char* kHttpUrlText = "an http:// or https:// URL";

// rsim's WebSocket client speaks ws:// only (net/websocket_client.h).
inline constexpr const char* kWebSocketUrl = "^ws://\\S+$";
inline constexpr const char* kWebSocketUrlText = "a ws://HOST:PORT URL";

inline constexpr const char* kProcessorUri =
    "^hf://[A-Za-z0-9][A-Za-z0-9._-]*/[A-Za-z0-9._-]+(@[A-Za-z0-9._-]+)?/"
    "([A-Za-z0-9._-]+/)*[A-Za-z0-9._-]+\\.[A-Za-z0-9]+$";
inline constexpr const char* kProcessorUriText = "hf://owner/repo[@rev]/path/file.ext";

// Identifiers of suites, tasks, joints and keys: a letter, then letters, digits, '_', '.', '/',
// '-'.
inline constexpr const char* kIdentifier = "^[A-Za-z][A-Za-z0-9_./-]*$";

}  // namespace rsim::manifest::patterns
