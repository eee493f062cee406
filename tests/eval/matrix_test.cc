// The compatibility matrix against its hand-written expectation, and `custom` rigs checked
// against a user scene through the robot file that describes it.

#include "eval/matrix.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "eval/check_command.h"
#include "eval/cli.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

const fs::path kRoot = RSIM_SOURCE_DIR;
const fs::path kCustom = kRoot / "tests/testdata/custom";

TEST(MatrixTest, EveryVerdictAndReasonAsWrittenByHand) {
  const Workspace ws = Workspace::Discover();
  const auto cells = CheckMatrix(ws, kRoot / "rskills/compatibility_matrix.yaml");
  // One row per in-tree skill, one column per registered embodiment.
  EXPECT_EQ(cells.size(), ws.SkillManifests().size() * ws.embodiments().names().size());
  for (const MatrixCell& c : cells) {
    EXPECT_TRUE(c.matches) << c.skill << " on " << c.embodiment << ": " << c.why;
  }
  auto cell = [&](const std::string& skill, const std::string& embodiment) {
    return *std::find_if(cells.begin(), cells.end(), [&](const MatrixCell& c) {
      return c.skill == skill && c.embodiment == embodiment;
    });
  };
  EXPECT_TRUE(cell("diffusion-pusht", "pusht").compatible);
  const MatrixCell aloha_on_franka = cell("act-aloha", "franka_panda");
  EXPECT_FALSE(aloha_on_franka.compatible);
  EXPECT_THAT(
      aloha_on_franka.failed,
      ::testing::IsSupersetOf({"embodiment", "sensor observation.images.top", "action_contract"}));
}

TEST(MatrixTest, CheckAllExitsOneWhenAVerdictDiffers) {
  const fs::path wrong =
      fs::path(rsim::testing::UniqueTempPath("rsim_wrong_matrix").string() + ".yaml");
  std::ifstream in(kRoot / "rskills/compatibility_matrix.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("compatible: [pusht]"), 19, "compatible: [aloha]");
  std::ofstream(wrong) << yaml;
  std::ostringstream out;
  EXPECT_EQ(CheckAllCommand(Workspace::Discover(), wrong, out), kExitGateFailed);
  EXPECT_THAT(
      out.str(),
      AllOf(HasSubstr("MISMATCH diffusion-pusht on aloha: incompatible, expected compatible"),
            HasSubstr("MISMATCH diffusion-pusht on pusht: compatible, expected incompatible")));
  fs::remove(wrong);
}

std::pair<int, std::string> CheckCustom(const std::string& manifest,
                                        const fs::path& robot = kCustom / "arm_robot.yaml") {
  CheckOptions options;
  options.skill = (kCustom / manifest).string();
  options.scene = (kCustom / "arm.xml").string();
  options.robot = robot.string();
  std::ostringstream out;
  const int code = CheckCommand(Workspace::Discover(), options, out);
  return {code, out.str()};
}

TEST(CustomRigTest, FittingManifestPasses) {
  const auto [code, report] = CheckCustom("fits.rskill.yaml");
  EXPECT_EQ(code, kExitOk) << report;
  EXPECT_THAT(report, HasSubstr("compatible: thirdparty/reach-custom-arm on custom_arm"));
}

TEST(CustomRigTest, EachFaultIsNamed) {
  auto [code, report] = CheckCustom("wrong_n_dof.rskill.yaml");
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(
      report,
      HasSubstr(
          "FAIL actuators_required[0] joint_position: n_dof; expected 4; found 3 in group 2"));
  std::tie(code, report) = CheckCustom("wrong_kind.rskill.yaml");
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(report, AllOf(HasSubstr("FAIL actuators_required[0] joint_velocity: the robot "
                                      "advertises a group of this kind"),
                            HasSubstr("joint_position (group 2, 3 dof, key action.arm)")));
  std::tie(code, report) = CheckCustom("missing_camera.rskill.yaml");
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(
      report,
      AllOf(HasSubstr("FAIL sensor observation.images.scene: a camera with this feature key"),
            HasSubstr("found camera keys: observation.images.wrist")));
}

TEST(CustomRigTest, TheRobotFileIsVerifiedAgainstTheUserScene) {
  const fs::path dir = rsim::testing::UniqueTempPath("rsim_custom_robot");
  fs::create_directories(dir);
  fs::copy_file(kCustom / "arm.xml", dir / "arm.xml", fs::copy_options::overwrite_existing);
  std::ifstream in(kCustom / "arm_robot.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("group: 2"), 8, "group: 3");  // the scene puts them in group 2
  std::ofstream(dir / "arm_robot.yaml") << yaml;
  const auto [code, report] = CheckCustom("fits.rskill.yaml", dir / "arm_robot.yaml");
  EXPECT_EQ(code, kExitMismatch);
  EXPECT_THAT(report,
              AllOf(HasSubstr("FAIL robot file: actuator yaw serves group 3 (joint_position)"),
                    HasSubstr("found MJCF group 2")));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rsim::eval
