#include "sim/cartesian_controller.h"

#include <cmath>
#include <filesystem>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "manifest/robot_description.h"
#include "sim/action_map.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::sim {
namespace {

const std::filesystem::path kRoot = RSIM_SOURCE_DIR;

// A task scene of a real arm at its home keyframe, with the robot file's cartesian group bound
// alone (and the joint group, to compare against).
struct Arm {
  explicit Arm(const std::string& embodiment, const std::string& task)
      : spec(LoadTaskSpec(kRoot / "embodiments" / embodiment / task / "task.yaml")),
        model(LoadModel(spec.scene_xml)),
        robot(manifest::LoadRobot(spec.robot_file).robot),
        data(mj_makeData(model.get())) {
    mj_resetDataKeyframe(model.get(), data.get(), mj_name2id(model.get(), mjOBJ_KEY, "home"));
    mj_forward(model.get(), data.get());
    for (const auto& g : robot.action_groups) {
      if (g.controller) cartesian = &g;
    }
  }
  // The site pose reached by the driven joints at their new ctrl (kinematics only).
  void PoseAtCtrl(const CartesianController& c, mjtNum pos[3], mjtNum quat[4]) const {
    DataPtr probe(mj_makeData(model.get()));
    mju_copy(probe->qpos, data->qpos, model->nq);
    for (std::size_t j = 0; j < c.qpos_addresses().size(); ++j) {
      const int a = Actuator(c, j);
      // Gravity feed-forward sets ctrl off the kinematic target by qfrc_bias / kp; undo it.
      const double feedforward =
          c.spec().gravity_feedforward
              ? data->qfrc_bias[c.dof_addresses()[j]] / model->actuator_gainprm[a * mjNGAIN]
              : 0.0;
      probe->qpos[c.qpos_addresses()[j]] = data->ctrl[a] - feedforward;
    }
    mj_kinematics(model.get(), probe.get());
    mju_copy3(pos, probe->site_xpos + 3 * c.site_id());
    mju_mat2Quat(quat, probe->site_xmat + 9 * c.site_id());
  }
  // The actuator driving driven joint j (the joint group's dof j).
  int Actuator(const CartesianController& /*c*/, std::size_t j) const {
    const manifest::ActionGroup* joints = robot.FindGroup(cartesian->controller->drives_group);
    return mj_name2id(model.get(), mjOBJ_ACTUATOR, joints->dofs[j].actuator.name.c_str());
  }
  CartesianController Controller() const {
    return CartesianController(*model, robot, *cartesian, ExtractSurface(*model, "scene"));
  }

  TaskSpec spec;
  ModelPtr model;
  manifest::RobotDescription robot;
  DataPtr data;
  const manifest::ActionGroup* cartesian = nullptr;
};

double AngleBetween(const mjtNum a[4], const mjtNum b[4]) {
  mjtNum v[3];
  mju_subQuat(v, a, b);
  return mju_norm3(v);
}

// The group's command for a target pose is the one that, applied, puts the site at the target:
// CommandFor and Apply are inverses, and the IK converges within a control step, on each arm
// (2 cm out and 2 cm up, the orientation held; a sideways move with the orientation held is
// near-singular for the 6-DoF WidowX at home, whose forearm and wrist rolls nearly line up).
class EveryCartesianArm : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(EveryCartesianArm, CommandForATargetReachesIt) {
  const Arm arm(GetParam().first, GetParam().second);
  ASSERT_NE(arm.cartesian, nullptr) << GetParam().first << " has no cartesian group";
  const CartesianController c = arm.Controller();
  mjtNum start[3], start_quat[4];
  mju_copy3(start, arm.data->site_xpos + 3 * c.site_id());
  mju_mat2Quat(start_quat, arm.data->site_xmat + 9 * c.site_id());
  // "Out" is along the base's x axis, which the UR bases turn to world y.
  const double* base =
      arm.model->body_quat +
      4 * mj_name2id(arm.model.get(), mjOBJ_BODY, arm.cartesian->controller->frame_body->c_str());
  mjtNum out[3];
  const mjtNum x[3] = {0.02, 0, 0};
  mju_rotVecQuat(out, x, base);
  const std::array<double, 3> pos = {start[0] + out[0], start[1] + out[1], start[2] + 0.02};
  const std::array<double, 4> quat = {start_quat[0], start_quat[1], start_quat[2], start_quat[3]};
  std::vector<double> command(c.dim());
  c.CommandFor(*arm.data, pos, quat, command);
  EXPECT_EQ(c.Apply(command, *arm.data), 0);
  mjtNum reached[3], reached_quat[4];
  arm.PoseAtCtrl(c, reached, reached_quat);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(reached[k], pos[k], 5e-4) << "axis " << k;
  EXPECT_LT(AngleBetween(reached_quat, start_quat), 5e-3);
}

TEST(CartesianControllerTest, RotationsReachTheTargetOrientation) {
  // The Panda (7 DoF): 0.1 rad about a tilted axis, and 1 cm up.
  const Arm arm("franka_panda", "pick_place");
  const CartesianController c = arm.Controller();
  mjtNum start_quat[4], turn[4], target[4];
  mju_mat2Quat(start_quat, arm.data->site_xmat + 9 * c.site_id());
  const mjtNum axis[3] = {0.6, 0, 0.8};
  mju_axisAngle2Quat(turn, axis, 0.1);
  mju_mulQuat(target, turn, start_quat);
  const mjtNum* site = arm.data->site_xpos + 3 * c.site_id();
  const std::array<double, 3> pos = {site[0], site[1], site[2] + 0.01};
  std::vector<double> command(c.dim());
  c.CommandFor(*arm.data, pos, {target[0], target[1], target[2], target[3]}, command);
  // In the base frame (the world's here) the rotation part is the axis times the angle, scaled.
  EXPECT_NEAR(command[3], 0.06 / c.spec().rotation_scale, 1e-9);
  EXPECT_NEAR(command[5], 0.08 / c.spec().rotation_scale, 1e-9);
  c.Apply(command, *arm.data);
  mjtNum reached[3], reached_quat[4];
  arm.PoseAtCtrl(c, reached, reached_quat);
  EXPECT_LT(AngleBetween(reached_quat, target), 2e-3);
  EXPECT_NEAR(reached[2], pos[2], 5e-4);
}

INSTANTIATE_TEST_SUITE_P(
    Arms, EveryCartesianArm,
    ::testing::Values(std::pair{"franka_panda", "pick_place"}, std::pair{"sawyer", "push"},
                      std::pair{"ur5e", "push_to_target"}, std::pair{"ur10e", "push_to_target"},
                      std::pair{"google_robot", "pick_can"}, std::pair{"widowx", "put_on_towel"}),
    [](const auto& param_info) { return std::string(param_info.param.first); });

TEST(CartesianControllerTest, ZeroDeltaHoldsTheMeasuredJoints) {
  const Arm arm("franka_panda", "pick_place");
  const CartesianController c = arm.Controller();
  const std::vector<double> zero(c.dim(), 0.0);
  c.Apply(zero, *arm.data);
  for (std::size_t j = 0; j < c.qpos_addresses().size(); ++j) {
    // At the posture the null-space pull is zero too.
    EXPECT_NEAR(arm.data->ctrl[arm.Actuator(c, j)], arm.data->qpos[c.qpos_addresses()[j]], 1e-9);
  }
}

TEST(CartesianControllerTest, DeltasAreInTheBaseFrameAndScaled) {
  // The UR5e's base is turned 90 degrees about z: base +x is world +y. 0.4 units of 0.05 m.
  const Arm arm("ur5e", "push_to_target");
  const CartesianController c = arm.Controller();
  mjtNum start[3];
  mju_copy3(start, arm.data->site_xpos + 3 * c.site_id());
  const std::vector<double> forward = {0.4, 0, 0, 0, 0, 0};
  c.Apply(forward, *arm.data);
  EXPECT_TRUE(c.spec().gravity_feedforward);
  mjtNum moved[3], quat[4];
  arm.PoseAtCtrl(c, moved, quat);
  EXPECT_NEAR(moved[0] - start[0], 0.0, 5e-4);
  EXPECT_NEAR(moved[1] - start[1], 0.02, 5e-4);
  EXPECT_NEAR(moved[2] - start[2], 0.0, 5e-4);
}

TEST(CartesianControllerTest, ClipsActionsAndBoundsJointSteps) {
  const Arm arm("franka_panda", "pick_place");
  const CartesianController c = arm.Controller();
  // 3 units on x is clipped to 1 (5 cm), and counted; a 5 cm step needs more than the elbow's
  // 0.2 rad bound, so the joints stop there and the site falls short of 5 cm.
  const std::vector<double> far = {3, 0, 0, 0, 0, 0};
  EXPECT_EQ(c.Apply(far, *arm.data), 1);
  double largest = 0;
  for (std::size_t j = 0; j < c.qpos_addresses().size(); ++j) {
    const double moved = arm.data->ctrl[arm.Actuator(c, j)] - arm.data->qpos[c.qpos_addresses()[j]];
    largest = std::max(largest, std::abs(moved));
  }
  EXPECT_NEAR(largest, c.spec().max_joint_step, 1e-12);
  mjtNum reached[3], quat[4];
  arm.PoseAtCtrl(c, reached, quat);
  const double moved_x = reached[0] - arm.data->site_xpos[3 * c.site_id()];
  EXPECT_GT(moved_x, 0.03);
  EXPECT_LT(moved_x, 0.05);
}

TEST(CartesianControllerTest, ReadPoseIsTheSiteInTheBaseFrame) {
  const Arm arm("franka_panda", "pick_place");  // link0 at the world origin, unrotated
  const CartesianController c = arm.Controller();
  std::vector<double> pose(c.dim());
  c.ReadPose(*arm.data, pose);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pose[k], arm.data->site_xpos[3 * c.site_id() + k], 1e-12);
  mjtNum quat[4], back[4];
  mju_mat2Quat(quat, arm.data->site_xmat + 9 * c.site_id());
  const mjtNum axis_angle[3] = {pose[3], pose[4], pose[5]};
  const mjtNum angle = mju_norm3(axis_angle);
  const mjtNum axis[3] = {pose[3] / angle, pose[4] / angle, pose[5] / angle};
  mju_axisAngle2Quat(back, axis, angle);
  EXPECT_LT(AngleBetween(back, quat), 1e-9);
}

TEST(CartesianControllerTest, RollPitchYawAndAxisAngleNameTheSameRotation) {
  // WidowX takes roll-pitch-yaw (extrinsic x, y, z). The same group with axis-angle, given the
  // axis-angle of Rz(yaw) Ry(pitch) Rx(roll), must write the same joint targets.
  const Arm arm("widowx", "put_on_towel");
  const CartesianController rpy = arm.Controller();
  ASSERT_EQ(rpy.spec().rotation, "rpy");
  manifest::ActionGroup as_axis_angle = *arm.cartesian;
  as_axis_angle.controller->rotation = "axis_angle";
  const CartesianController axis_angle(*arm.model, arm.robot, as_axis_angle,
                                       ExtractSurface(*arm.model, "scene"));
  const double roll = 0.05, pitch = -0.03, yaw = 0.02;
  mjtNum qx[4], qy[4], qz[4], zy[4], q[4], v[3];
  const mjtNum x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
  mju_axisAngle2Quat(qx, x, roll);
  mju_axisAngle2Quat(qy, y, pitch);
  mju_axisAngle2Quat(qz, z, yaw);
  mju_mulQuat(zy, qz, qy);
  mju_mulQuat(q, zy, qx);
  mju_quat2Vel(v, q, 1);
  const std::vector<double> as_rpy = {0.01, 0, 0, roll, pitch, yaw};
  const std::vector<double> as_vector = {0.01, 0, 0, v[0], v[1], v[2]};
  rpy.Apply(as_rpy, *arm.data);
  const std::vector<double> from_rpy(arm.data->ctrl, arm.data->ctrl + 6);
  axis_angle.Apply(as_vector, *arm.data);
  for (int j = 0; j < 6; ++j)
    EXPECT_NEAR(arm.data->ctrl[j], from_rpy[static_cast<std::size_t>(j)], 1e-9);
  // And CommandFor inverts the form: the command for the pose the rpy command aims at is it.
  mjtNum site_quat[4], aimed[4];
  mju_mat2Quat(site_quat, arm.data->site_xmat + 9 * rpy.site_id());
  mju_mulQuat(aimed, q, site_quat);  // the base frame is the world's here
  const mjtNum* p = arm.data->site_xpos + 3 * rpy.site_id();
  std::vector<double> back(6);
  rpy.CommandFor(*arm.data, {p[0] + 0.01, p[1], p[2]}, {aimed[0], aimed[1], aimed[2], aimed[3]},
                 back);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(back[i], as_rpy[i], 1e-9) << "component " << i;
}

// cartesian_pose: an absolute pose in the base frame, in each rotation form; CommandFor gives
// the pose back, and Apply reaches it.
class PoseForms : public ::testing::TestWithParam<const char*> {};

TEST_P(PoseForms, AnAbsolutePoseIsReached) {
  Arm arm("franka_panda", "pick_place");
  manifest::ActionGroup pose = *arm.cartesian;
  pose.control_mode = "cartesian_pose";
  pose.controller->rotation = GetParam();
  pose.controller->position_scale = 1.0;
  pose.controller->rotation_scale = 1.0;
  pose.controller->action_clip.reset();
  const CartesianController c(*arm.model, arm.robot, pose, ExtractSurface(*arm.model, "scene"));
  EXPECT_FALSE(c.is_delta());
  const mjtNum* site = arm.data->site_xpos + 3 * c.site_id();
  mjtNum start_quat[4], turn[4], target[4];
  mju_mat2Quat(start_quat, arm.data->site_xmat + 9 * c.site_id());
  const mjtNum axis[3] = {0, 0, 1};
  mju_axisAngle2Quat(turn, axis, 0.1);
  mju_mulQuat(target, turn, start_quat);
  const std::array<double, 3> pos = {site[0] + 0.01, site[1] - 0.01, site[2] - 0.01};
  std::vector<double> command(c.dim());
  c.CommandFor(*arm.data, pos, {target[0], target[1], target[2], target[3]}, command);
  // link0 is the world's frame here: the position part is the target itself.
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(command[k], pos[k], 1e-12);
  c.Apply(command, *arm.data);
  mjtNum reached[3], reached_quat[4];
  arm.PoseAtCtrl(c, reached, reached_quat);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(reached[k], pos[k], 5e-4);
  EXPECT_LT(AngleBetween(reached_quat, target), 2e-3);
  // ReadPose reads the pose in the same form.
  std::vector<double> now(c.dim());
  c.ReadPose(*arm.data, now);
  EXPECT_NEAR(now[2], site[2], 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Forms, PoseForms, ::testing::Values("quaternion", "axis_angle", "rot6d"));

TEST(CartesianControllerTest, ACopyHasItsOwnScratch) {
  const Arm arm("franka_panda", "pick_place");
  const CartesianController a = arm.Controller();
  const CartesianController b = a;  // NOLINT(performance-unnecessary-copy-initialization)
  const std::vector<double> step = {0.2, 0.1, -0.1, 0.05, 0, 0};
  a.Apply(step, *arm.data);
  std::vector<double> from_a(arm.data->ctrl, arm.data->ctrl + arm.model->nu);
  b.Apply(step, *arm.data);
  std::vector<double> from_b(arm.data->ctrl, arm.data->ctrl + arm.model->nu);
  EXPECT_EQ(from_a, from_b);  // same input, same targets, bit for bit
}

TEST(CartesianControllerTest, BuildAllLeavesTheCartesianModeOut) {
  const Arm arm("franka_panda", "pick_place");
  const ActionMap all = ActionMap::BuildAll(*arm.model, arm.robot);
  EXPECT_EQ(all.dim(), 8u);  // 7 joints and the gripper: the default mode
  EXPECT_TRUE(all.cartesian().empty());
  const ActionMap cart = ActionMap::Build(
      *arm.model, arm.robot, {{0, 3, 6, "action", 0, ""}, {1, 2, 1, "action.gripper", 6, ""}});
  ASSERT_EQ(cart.dim(), 7u);
  EXPECT_EQ(cart.cartesian().size(), 1u);
  EXPECT_TRUE(cart.dofs()[0].cartesian_delta);
  EXPECT_EQ(cart.dofs()[0].actuator_id, -1);
  EXPECT_TRUE(cart.dofs()[6].is_gripper);
  // The state: the site's pose (6) then the gripper's opening.
  std::vector<double> state(cart.dim());
  cart.ReadState(*arm.data, state);
  EXPECT_NEAR(state[2], arm.data->site_xpos[3 * cart.cartesian()[0].controller.site_id() + 2],
              1e-12);
}

TEST(CartesianControllerTest, MissingSiteIsNamed) {
  Arm arm("franka_panda", "pick_place");
  manifest::ActionGroup broken = *arm.cartesian;
  broken.controller->site = "no_such_site";
  try {
    CartesianController(*arm.model, arm.robot, broken, ExtractSurface(*arm.model, "scene"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no site 'no_such_site'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("action group 3 (cartesian_delta)"), std::string::npos);
  }
}

// Worker threads share one session's ActionMap: concurrent calls must give each caller what a
// call alone gives it (each call leases its own scratch).
TEST(CartesianControllerTest, ConcurrentCallsGiveTheSequentialResults) {
  const Arm arm("franka_panda", "pick_place");
  const CartesianController c = arm.Controller();
  constexpr int kCalls = 300;
  auto command = [](int thread, int i) {
    const double s = 0.001 * (i % 17) * (thread == 0 ? 1 : -1);
    return std::vector<double>{s, -s, 2 * s, s, 0, -s};
  };
  std::vector<std::vector<double>> alone(2), together(2);
  for (int t = 0; t < 2; ++t) {
    DataPtr d(mj_copyData(nullptr, arm.model.get(), arm.data.get()));
    for (int i = 0; i < kCalls; ++i) {
      c.Apply(command(t, i), *d);
      alone[static_cast<std::size_t>(t)].insert(alone[static_cast<std::size_t>(t)].end(), d->ctrl,
                                                d->ctrl + 7);
    }
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      DataPtr d(mj_copyData(nullptr, arm.model.get(), arm.data.get()));
      for (int i = 0; i < kCalls; ++i) {
        c.Apply(command(t, i), *d);
        together[static_cast<std::size_t>(t)].insert(together[static_cast<std::size_t>(t)].end(),
                                                     d->ctrl, d->ctrl + 7);
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(together, alone);
}

}  // namespace
}  // namespace rsim::sim
