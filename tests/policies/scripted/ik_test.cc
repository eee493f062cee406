// Damped-least-squares IK (policies/scripted/ik.h) on ALOHA's arms: a reachable pose is reached
// without touching the reference state, an unreachable one ends unconverged inside the joint
// ranges, and bad sites and joints are refused.

#include "policies/scripted/ik.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/task_fixture.h"

namespace rsim::policies::scripted {
namespace {

using ::testing::HasSubstr;

// The DoF addresses of one arm's joints, from the action map.
std::vector<int> ArmDofs(const testing::TaskFixture& f, const std::string& side) {
  std::vector<int> dofs;
  for (const sim::DofMap& dof : f.actions.dofs()) {
    if (dof.joint.rfind(side + "/", 0) == 0 && !dof.is_gripper) dofs.push_back(dof.dof_address);
  }
  return dofs;
}

TEST(SiteIkTest, ReachesAPoseOfKnownJointsWithoutWritingTheReference) {
  const testing::TaskFixture f("aloha", "transfer_cube");
  const sim::DataPtr data = f.Reset(0);
  const std::vector<double> before(data->qpos, data->qpos + f.model->nq);
  const int site = mj_name2id(f.model.get(), mjOBJ_SITE, "right/gripper_site");
  SiteIk ik(*f.model, site, ArmDofs(f, "right"));
  ASSERT_EQ(ik.size(), 6u);
  const std::vector<double> home = {0, -0.96, 1.16, 0, -0.3, 0};
  std::vector<double> goal = {0.2, -0.7, 0.9, 0.1, 0.5, -0.3};
  IkTarget target;
  ik.Forward(*data, goal, target.pos, target.quat);

  std::vector<double> q = home;
  const IkResult result = ik.Solve(*data, target, q);
  EXPECT_TRUE(result.converged) << result.iterations << " iterations " << result.position_error
                                << " " << result.rotation_error;
  EXPECT_LT(result.position_error, 1e-4);
  EXPECT_LT(result.rotation_error, 1e-3);
  std::array<double, 3> pos;
  std::array<double, 4> quat;
  ik.Forward(*data, q, pos, quat);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(pos[i], target.pos[i], 1e-4);
  EXPECT_EQ(std::vector<double>(data->qpos, data->qpos + f.model->nq), before);

  // Position only: converges as well, from the same seed.
  target.use_orientation = false;
  q = home;
  EXPECT_TRUE(ik.Solve(*data, target, q).converged);
}

TEST(SiteIkTest, UnreachableTargetEndsUnconvergedWithinTheJointRanges) {
  const testing::TaskFixture f("aloha", "transfer_cube");
  const sim::DataPtr data = f.Reset(0);
  const int site = mj_name2id(f.model.get(), mjOBJ_SITE, "left/gripper_site");
  const std::vector<int> dofs = ArmDofs(f, "left");
  SiteIk ik(*f.model, site, dofs);
  IkTarget target;
  target.pos = {3.0, 0.5, 0.2};
  std::vector<double> q(ik.size(), 0.0);
  const IkResult result = ik.Solve(*data, target, q);
  EXPECT_FALSE(result.converged);
  EXPECT_GT(result.position_error, 1.0);
  for (std::size_t j = 0; j < q.size(); ++j) {
    const int joint = f.model->dof_jntid[dofs[j]];
    EXPECT_GE(q[j], f.model->jnt_range[2 * joint]);
    EXPECT_LE(q[j], f.model->jnt_range[2 * joint + 1]);
  }
}

TEST(SiteIkTest, RejectsABadSiteAndAFreeJoint) {
  const testing::TaskFixture f("aloha", "transfer_cube");
  EXPECT_THROW(SiteIk(*f.model, f.model->nsite, ArmDofs(f, "left")), Error);
  const int cube = mj_name2id(f.model.get(), mjOBJ_JOINT, "cube_joint");
  try {
    SiteIk ik(*f.model, 0, {f.model->jnt_dofadr[cube]});
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'cube_joint' is not a hinge or slide joint"));
  }
  EXPECT_THROW(SiteIk(*f.model, 0, {}), Error);
}

}  // namespace
}  // namespace rsim::policies::scripted
