#pragma once

// What this rsim binary is and was built from, for provenance: result files, bench records,
// `rsim --version`.

#include <string_view>

namespace rsim::eval {

// The project version (CMake's PROJECT_VERSION), e.g. "0.1.0".
std::string_view RsimVersion();

// The git commit the binary was built from (12 hex digits), or "unknown" when built outside a
// git checkout. Read at every build, not at configure time, so it names the commit that was
// checked out when the binary was linked.
std::string_view BuildRevision();

}  // namespace rsim::eval
