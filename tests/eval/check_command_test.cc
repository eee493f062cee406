#include "eval/check_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "eval/cli.h"
#include "tests/manifest/test_util.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

using manifest::testing::WithKey;
using ::testing::AllOf;
using ::testing::HasSubstr;

// act-aloha's requirements in one-line form, so a test can break one at a time.
constexpr char kAloha[] = R"(name: OpenRAL/rskill-act-test
version: 0.1.0
kind: vla
model_family: act
embodiment_tags: [aloha]
sensors_required: [{modality: rgb, vla_feature_key: observation.images.top, min_width: 640, min_height: 480}]
actuators_required: [{kind: joint_position, control_mode_semantics: {mode: absolute}}]
weights_uri: hf://lerobot/act_aloha_sim_transfer_cube_human
chunk_size: 100
latency_budget: {per_chunk_ms: 25}
description: ACT test skill.
actions: [transfer]
)";

class CheckTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& yaml) {
    const std::filesystem::path dir = rsim::testing::UniqueTempPath("rsim_check");
    std::filesystem::create_directories(dir);
    dirs_.push_back(dir);
    std::ofstream(dir / "rskill.yaml") << yaml;
    return (dir / "rskill.yaml").string();
  }
  void TearDown() override {
    for (const auto& dir : dirs_) std::filesystem::remove_all(dir);
  }
  // Runs `rsim check` on `yaml`; returns {exit code, report text}.
  std::pair<int, std::string> Check(const std::string& yaml) {
    std::ostringstream out;
    CheckOptions options;
    options.skill = Write(yaml);
    const int code = CheckCommand(Workspace::Discover(), options, out);
    return {code, out.str()};
  }
  std::vector<std::filesystem::path> dirs_;
};

TEST_F(CheckTest, InTreeActAlohaPasses) {
  CheckOptions options;
  options.skill = "act-aloha";
  std::ostringstream out;
  EXPECT_EQ(CheckCommand(Workspace::Discover(), options, out), kExitOk) << out.str();
  EXPECT_THAT(out.str(), AllOf(HasSubstr("compatible: OpenRAL/rskill-act-aloha on aloha"),
                               HasSubstr("n_dof filled from the robot; expected ; found 14"),
                               HasSubstr("action dim 14")));
}

// The Panda offers two modes over its arm joints. smolvla-libero declares LIBERO's end-effector
// delta and binds the cartesian group, naming its controller; the joint-position expert binds the
// joint group; a skill asking for both is refused naming the joints they share.
TEST_F(CheckTest, ThePandaBindsTheModeEachSkillDeclares) {
  std::ostringstream out;
  CheckOptions options;
  options.skill = "smolvla-libero";
  options.embodiment = "franka_panda";
  EXPECT_EQ(CheckCommand(Workspace::Discover(), options, out), kExitOk) << out.str();
  EXPECT_THAT(out.str(),
              AllOf(HasSubstr("PASS actuators_required[0] cartesian_delta: n_dof; expected 6; "
                              "found 6 in group 3"),
                    HasSubstr("PASS actuators_required[0] cartesian_delta: controller; expected ; "
                              "found differential IK (damped least squares, lambda 0.05, 5 "
                              "iterations) at site grip_site onto group 1's 7 joints; frame base "
                              "(link0); rotation axis_angle; 0.05 m and 0.5 rad per unit, actions "
                              "clipped to +-1"),
                    HasSubstr("action dim 7")));

  std::ostringstream joints;
  options.skill = "scripted-franka-panda-pick-place";
  options.json = true;
  EXPECT_EQ(CheckCommand(Workspace::Discover(), options, joints), kExitOk);
  const nlohmann::json report = nlohmann::json::parse(joints.str());
  EXPECT_EQ(report["actuator_bindings"][0]["group"], 1);
  EXPECT_EQ(report["actuator_bindings"][0]["n_dof"], 7);

  std::string both(kAloha);
  both = WithKey(both, "embodiment_tags", "embodiment_tags: [franka_panda]");
  both =
      WithKey(both, "sensors_required",
              "sensors_required: [{modality: rgb, vla_feature_key: observation.images.camera1}]");
  both = WithKey(both, "actuators_required",
                 "actuators_required: [{kind: joint_position, control_mode_semantics: {mode: "
                 "absolute}}, {kind: cartesian_delta, control_mode_semantics: {mode: delta, "
                 "reference_frame: base}}]");
  const auto [code, text] = Check(both);
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(text, HasSubstr("FAIL actuators_required[1] cartesian_delta: drives joints no other "
                              "bound group drives; expected one bound group per joint; found "
                              "group 3 (cartesian_delta) and group 1 both drive joint1, joint2, "
                              "joint3, joint4, joint5, joint6, joint7; bind one mode per joint"));
}

// A reference task brings its own scene and robot file: Meta-World's Sawyer, whose 4-D action
// (mocap delta and grip) smolvla-metaworld declares; rsim's own Sawyer has no such group.
TEST_F(CheckTest, ATaskChecksAgainstItsOwnSceneAndRobot) {
  std::ostringstream out;
  CheckOptions options;
  options.skill = "smolvla-metaworld";
  options.embodiment = "sawyer";
  options.task = "reach_metaworld";
  EXPECT_EQ(CheckCommand(Workspace::Discover(), options, out), kExitOk) << out.str();
  EXPECT_THAT(out.str(),
              AllOf(HasSubstr("compatible: OpenRAL/rskill-smolvla-metaworld on sawyer_metaworld"),
                    HasSubstr("found mocap weld: mocap body mocap moves by 0.01 m per unit, "
                              "actions clipped to +-1, in float32"),
                    HasSubstr("action dim 4")));
  std::ostringstream own;
  options.task.clear();
  EXPECT_EQ(CheckCommand(Workspace::Discover(), options, own), kExitMismatch);
  EXPECT_THAT(own.str(), HasSubstr("FAIL actuators_required[0] cartesian_delta: n_dof; expected 3; "
                                   "found 6 in group 3"));
}

// gym-aloha's own scene, as its wheel ships it (scripts/fetch_gym_aloha.sh unpacks it at set-up),
// checked as a new user would: `rsim check --scene ... --robot ...`. Its actuators have no names
// or groups, and each gripper is two fingers; the robot file binds them by joint.
TEST_F(CheckTest, GymAlohasOwnSceneChecksWithActuatorsBoundByJoint) {
  const std::filesystem::path assets =
      std::filesystem::path(RSIM_SOURCE_DIR) / ".deps/gym_aloha-0.1.5/assets";
  if (!std::filesystem::exists(assets / "bimanual_viperx_transfer_cube.xml")) {
    GTEST_SKIP() << "no " << assets << ": run bash scripts/fetch_gym_aloha.sh";
  }
  const std::filesystem::path dir = rsim::testing::UniqueTempPath("rsim_check_gym");
  dirs_.push_back(dir);
  std::filesystem::copy(assets, dir);
  auto check = [&](const std::string& robot_yaml) {
    std::ofstream(dir / "robot.yaml") << robot_yaml;
    CheckOptions options;
    options.skill = "act-aloha";
    options.scene = (dir / "bimanual_viperx_transfer_cube.xml").string();
    options.robot = (dir / "robot.yaml").string();
    std::ostringstream out;
    const int code = CheckCommand(Workspace::Discover(), options, out);
    return std::pair<int, std::string>{code, out.str()};
  };
  // The robot file of the gym-aloha tasks, given the scene beside it as a user would.
  std::stringstream text;
  text << std::ifstream(std::filesystem::path(RSIM_SOURCE_DIR) /
                        "embodiments/aloha/gym_aloha_robot.yaml")
              .rdbuf();
  const std::string robot = "mjcf: bimanual_viperx_transfer_cube.xml\n" + text.str();
  const auto [code, report] = check(robot);
  EXPECT_EQ(code, kExitOk) << report;
  EXPECT_THAT(report,
              AllOf(HasSubstr("compatible: OpenRAL/rskill-act-aloha on aloha_gym"),
                    HasSubstr("the actuator driving joint 'vx300s_left/left_finger' serves group "
                              "1 (joint_position)"),
                    HasSubstr("#6 (unnamed, drives vx300s_left/left_finger)"),
                    HasSubstr("the actuator driving joint 'vx300s_left/right_finger' mirrors "
                              "left/gripper in group 1"),
                    HasSubstr("action dim 14")));

  // Without the mirror, the second finger is an undeclared actuator.
  std::string unmirrored = robot;
  const std::string mirror = ", mirrored_by: {joint: vx300s_right/right_finger}";
  unmirrored.erase(unmirrored.find(mirror), mirror.size());
  const auto [code2, report2] = check(unmirrored);
  EXPECT_EQ(code2, kExitMismatch);
  EXPECT_THAT(report2, HasSubstr("scene actuator #15 (unnamed, drives vx300s_right/right_finger) "
                                 "belongs to a declared group"));
  // The MJCF groups (all 0) are not group 1 unless the robot file assigns them.
  std::string mjcf_groups = robot;
  mjcf_groups.replace(mjcf_groups.find("actuator_groups: robot_file"), 27, "actuator_groups: mjcf");
  const auto [code3, report3] = check(mjcf_groups);
  EXPECT_EQ(code3, kExitMismatch);
  EXPECT_THAT(report3, HasSubstr("found #0 (unnamed, drives vx300s_left/waist); MJCF group 0"));
}

TEST_F(CheckTest, EachFaultExitsThreeNamingTheMismatch) {
  const std::string cartesian =
      "actuators_required: [{kind: cartesian_delta, control_mode_semantics: {mode: delta, "
      "reference_frame: world}}]";
  auto [code, report] = Check(WithKey(kAloha, "actuators_required", cartesian));
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(report, AllOf(HasSubstr("FAIL actuators_required[0] cartesian_delta: the robot "
                                      "advertises a group of this kind; expected a cartesian_delta "
                                      "action group"),
                            HasSubstr("found the robot offers modes joint_position; groups: "
                                      "joint_position (group 1, 14 dof")));

  std::tie(code, report) = Check(WithKey(
      kAloha, "actuators_required",
      "actuators_required: [{kind: joint_torque, control_mode_semantics: {mode: absolute}}]"));
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(report, HasSubstr("FAIL actuators_required[0] joint_torque: the robot advertises a "
                                "group of this kind"));

  std::tie(code, report) = Check(WithKey(
      kAloha, "actuators_required",
      "actuators_required: [{kind: joint_position, n_dof: 7, control_mode_semantics: {mode: "
      "absolute}}]"));
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(report, HasSubstr("FAIL actuators_required[0] joint_position: n_dof; expected 7; "
                                "found 14 in group 1"));

  std::tie(code, report) = Check(
      WithKey(kAloha, "sensors_required",
              "sensors_required: [{modality: rgb, vla_feature_key: observation.images.cam_high}]"));
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(report, AllOf(HasSubstr("FAIL sensor observation.images.cam_high: a camera with this "
                                      "feature key"),
                            HasSubstr("observation.images.top")));

  std::tie(code, report) = Check(WithKey(
      kAloha, "sensors_required",
      "sensors_required: [{modality: rgb, vla_feature_key: observation.images.top, min_width: "
      "1920, min_height: 1080}]"));
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(report, HasSubstr("FAIL sensor observation.images.top: render size meets the "
                                "minimum; expected at least 1920x1080; found top renders at "
                                "640x480"));
}

TEST_F(CheckTest, AllFiveFaultsInOneReport) {
  std::string yaml = WithKey(kAloha, "sensors_required",
                             "sensors_required: [{modality: rgb, vla_feature_key: "
                             "observation.images.top, min_width: 1920, min_height: 1080}, "
                             "{modality: rgb, vla_feature_key: observation.images.cam_high}]");
  yaml = WithKey(yaml, "actuators_required",
                 "actuators_required: [{kind: joint_position, n_dof: 7, control_mode_semantics: "
                 "{mode: absolute}}, {kind: cartesian_delta, control_mode_semantics: {mode: delta, "
                 "reference_frame: world}}, {kind: joint_torque, control_mode_semantics: {mode: "
                 "absolute}}]");
  const auto [code, report] = Check(yaml);
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(report,
              AllOf(HasSubstr("n_dof; expected 7"), HasSubstr("cartesian_delta: the robot"),
                    HasSubstr("joint_torque: the robot"),
                    HasSubstr("observation.images.cam_high: a camera with this feature key"),
                    HasSubstr("at least 1920x1080")));
  EXPECT_THAT(report, HasSubstr("NOT compatible"));
}

TEST_F(CheckTest, JsonReport) {
  std::ostringstream out;
  CheckOptions options;
  options.skill = "act-aloha";
  options.json = true;
  EXPECT_EQ(CheckCommand(Workspace::Discover(), options, out), kExitOk);
  EXPECT_THAT(out.str(), AllOf(HasSubstr("\"compatible\": true"), HasSubstr("\"n_dof\": 14")));
}

TEST_F(CheckTest, UnknownEmbodimentIsBadInputWithASuggestion) {
  CheckOptions options;
  options.skill = "act-aloha";
  options.embodiment = "alohaa";
  try {
    RunCheck(Workspace::Discover(), options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                AllOf(HasSubstr("no embodiment 'alohaa'"), HasSubstr("did you mean 'aloha'?")));
  }
}

}  // namespace
}  // namespace rsim::eval
