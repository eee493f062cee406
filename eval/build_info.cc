#include "eval/build_info.h"

#include "eval/git_revision.h"  // generated into the build tree by cmake/GitRevision.cmake

namespace rsim::eval {

std::string_view RsimVersion() { return RSIM_VERSION; }

std::string_view BuildRevision() { return RSIM_GIT_REVISION; }

}  // namespace rsim::eval
