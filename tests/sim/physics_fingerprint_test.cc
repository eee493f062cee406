// MuJoCo's behavioural fingerprint (sim/physics_fingerprint.h) is 16 hex digits and the same on
// every call; Mesa's version is read out of GL_VERSION strings as drivers write them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/egl_context.h"
#include "sim/physics_fingerprint.h"

namespace rsim::sim {
namespace {

TEST(PhysicsFingerprintTest, IsStableAcrossCalls) {
  const std::string first = PhysicsFingerprint();
  EXPECT_THAT(first, ::testing::MatchesRegex("[0-9a-f]{16}"));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(PhysicsFingerprint(), first);
}

TEST(MesaVersionTest, ReadsMesaOutOfGlVersionAndSaysWhenThereIsNone) {
  EXPECT_EQ(MesaVersion("4.5 (Core Profile) Mesa 22.3.6"), "22.3.6");
  EXPECT_EQ(MesaVersion("4.5 (Compatibility Profile) Mesa 24.2.8-1~bpo12+1"), "24.2.8-1~bpo12+1");
  EXPECT_EQ(MesaVersion("3.1 Mesa 23.0.0 (git-abc)"), "23.0.0");
  EXPECT_EQ(MesaVersion("4.6.0 NVIDIA 550.54.15"), "none (4.6.0 NVIDIA 550.54.15)");
  EXPECT_EQ(MesaVersion("none (no camera rendered)"), "none (no camera rendered)");
}

}  // namespace
}  // namespace rsim::sim
