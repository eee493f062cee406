// The MuJoCo error guard: a MuJoCo error inside a guarded call returns to it, and the thread's
// guard is restored on every way out, so an error after a C++ exception thrown inside a guard is
// handled as designed instead of jumping into a dead stack frame.

#include "sim/mujoco_errors.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace rsim::sim {
namespace {

using ::testing::HasSubstr;

TEST(MujocoErrorsTest, AnErrorInsideAGuardReturnsFalseWithTheMessage) {
  std::string error;
  auto raise = [] { mju_error("guarded probe %d", 7); };
  EXPECT_FALSE(Guarded(raise, &error));
  EXPECT_THAT(error, HasSubstr("guarded probe 7"));
  auto fine = [] {};
  EXPECT_TRUE(Guarded(fine, &error));
}

TEST(MujocoErrorsTest, AThrowInsideTheGuardThenAnUnguardedErrorGetsTheDesignedMessage) {
  InstallMujocoLogHandler();
  std::string error;
  auto thrower = [] { throw std::runtime_error("thrown inside the guarded region"); };
  EXPECT_THROW(Guarded(thrower, &error), std::runtime_error);
  // Before the guard restored itself on a throw, this longjmp'd into the dead frame: SIGSEGV.
  ::testing::internal::CaptureStderr();
  mju_error("probe after a throw");
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(printed, HasSubstr("rsim: unguarded MuJoCo error: probe after a throw"));
}

TEST(MujocoErrorsTest, AThrowFromAnInnerGuardLeavesTheOuterOneInPlace) {
  std::string outer_error, inner_error;  // outside: a longjmp skips destructors inside
  auto outer = [&] {
    auto thrower = [] { throw std::runtime_error("inner"); };
    try {
      Guarded(thrower, &inner_error);
    } catch (const std::runtime_error&) {
    }
    mju_error("lands in the outer guard");
  };
  EXPECT_FALSE(Guarded(outer, &outer_error));
  EXPECT_THAT(outer_error, HasSubstr("lands in the outer guard"));
}

TEST(MujocoErrorsTest, RunMujocoRethrowsAnErrorAsAnExceptionOutsideTheJumpRegion) {
  try {
    RunMujoco("probe step", [] { mju_error("arena exhausted"); });
    FAIL() << "no MujocoError";
  } catch (const MujocoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("probe step: arena exhausted"));
  }
}

}  // namespace
}  // namespace rsim::sim
