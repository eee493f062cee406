// Skill folders and custom scenes come from outside: every file rsim reads from one and every
// file `--record` writes into one must resolve inside it with links followed. Each case here
// builds a folder as an attacker (or a careless copy) would, runs the real command line, and
// checks that rsim exits 2 naming the path and where it leads, and that nothing outside changed.

#include <sys/stat.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "eval/cli.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

struct CliRun {
  int code;
  std::string out, err;
};

CliRun Rsim(std::vector<std::string> args) {
  args.insert(args.begin(), "rsim");
  std::ostringstream out, err;
  const int code = RunCli(args, out, err);
  return {code, out.str(), err.str()};
}

const fs::path kSkills = fs::path(RSIM_SOURCE_DIR) / "rskills";

std::string ReadText(const fs::path& file) {
  std::stringstream s;
  s << std::ifstream(file, std::ios::binary).rdbuf();
  return s.str();
}

// Every file under `dir` with its content: what "nothing changed" is checked against.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    files[fs::relative(e.path(), dir).string()] =
        e.is_regular_file() ? ReadText(e.path()) : std::string("<dir>");
  }
  return files;
}

class UntrustedSkillTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = testing::UniqueTempPath("rsim_untrusted");
    skill_ = base_ / "skill";
    outside_ = base_ / "outside";
    fs::create_directories(skill_);
    fs::create_directories(outside_);
    std::ofstream(outside_ / "keep.txt") << "untouched\n";
  }
  void TearDown() override { fs::remove_all(base_); }

  // Copies the named files of an in-tree skill into skill_.
  void CopySkill(const std::string& name, const std::vector<std::string>& files) {
    for (const std::string& f : files) fs::copy_file(kSkills / name / f, skill_ / f);
  }
  void ExpectOutsideUnchanged(const std::map<std::string, std::string>& before) {
    EXPECT_EQ(Snapshot(outside_), before) << "something was written outside the skill folder";
  }

  fs::path base_, skill_, outside_;
};

TEST_F(UntrustedSkillTest, SymlinkedWeightsAreRefusedBeforeTheyAreRead) {
  CopySkill("act-aloha", {"rskill.yaml"});
  fs::create_symlink("/etc/passwd", skill_ / "act.onnx");
  const auto before = Snapshot(outside_);
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"run", "--skill", skill_.string(), "--episodes", "1"},
                                             {"validate", (skill_ / "rskill.yaml").string()}}) {
    const CliRun r = Rsim(args);
    EXPECT_EQ(r.code, kExitBadInput) << args[0];
    EXPECT_THAT(r.err, AllOf(HasSubstr("rskill.yaml:"),
                             HasSubstr("weights_uri: resolves outside "
                                       "the skill folder"),
                             HasSubstr((skill_ / "act.onnx").string() + "' -> /etc/passwd")))
        << args[0];
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("not an ONNX model"))) << args[0];
  }
  ExpectOutsideUnchanged(before);
}

TEST_F(UntrustedSkillTest, ASymlinkedEncoderIsRefusedEvenWhenItIsAValidModel) {
  CopySkill("diffusion-pusht", {"rskill.yaml", "denoiser.onnx"});
  fs::copy_file(kSkills / "diffusion-pusht" / "encoder.onnx", outside_ / "encoder.onnx");
  fs::create_symlink(outside_ / "encoder.onnx", skill_ / "encoder.onnx");
  const auto before = Snapshot(outside_);
  const CliRun r = Rsim({"run", "--skill", skill_.string(), "--episodes", "1"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, AllOf(HasSubstr("policy_extras.observation_encoder: error: resolves outside "
                                     "the skill folder"),
                           HasSubstr("-> " + fs::canonical(outside_ / "encoder.onnx").string())));
  ExpectOutsideUnchanged(before);
}

TEST_F(UntrustedSkillTest, ASymlinkedEvalFolderGetsNoRecordAndTheRunDoesNotStart) {
  CopySkill("scripted-aloha-transfer-cube", {"rskill.yaml", "expert.yaml"});
  fs::create_directory_symlink(outside_, skill_ / "eval");
  const auto before = Snapshot(outside_);
  const std::string manifest = ReadText(skill_ / "rskill.yaml");
  const auto start = std::chrono::steady_clock::now();
  const CliRun r = Rsim({"eval", "--skill", skill_.string(), "--suite", "rsim_aloha_transfer_cube",
                         "--record", "--out", (base_ / "run").string()});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, AllOf(HasSubstr((skill_ / "eval").string()),
                           HasSubstr("resolves outside the skill folder"),
                           HasSubstr("-> " + fs::canonical(outside_).string())));
  EXPECT_FALSE(fs::exists(outside_ / "rsim_aloha_transfer_cube.json"));
  EXPECT_FALSE(fs::exists(base_ / "run")) << "refused after the run started";
  EXPECT_LT(seconds, 20) << "the refusal came after the episodes, not before";
  EXPECT_EQ(ReadText(skill_ / "rskill.yaml"), manifest);
  ExpectOutsideUnchanged(before);
}

TEST_F(UntrustedSkillTest, ASymlinkedManifestIsRefusedByEveryCommand) {
  CopySkill("scripted-aloha-transfer-cube", {"expert.yaml"});
  fs::copy_file(kSkills / "scripted-aloha-transfer-cube" / "rskill.yaml", outside_ / "rskill.yaml");
  fs::create_symlink(outside_ / "rskill.yaml", skill_ / "rskill.yaml");
  const auto before = Snapshot(outside_);
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"validate", (skill_ / "rskill.yaml").string()},
           {"run", "--skill", skill_.string(), "--episodes", "1"},
           {"check", "--skill", skill_.string()},
           {"eval", "--skill", skill_.string(), "--suite", "rsim_aloha_transfer_cube", "--record",
            "--out", (base_ / "run").string()}}) {
    const CliRun r = Rsim(args);
    EXPECT_EQ(r.code, kExitBadInput) << args[0] << ": " << r.err;
    EXPECT_THAT(r.err, AllOf(HasSubstr((skill_ / "rskill.yaml").string() + "' -> " +
                                       fs::canonical(outside_ / "rskill.yaml").string()),
                             HasSubstr("resolves outside the skill folder")))
        << args[0];
  }
  ExpectOutsideUnchanged(before);
}

TEST_F(UntrustedSkillTest, AChainOfLinksThroughDotDotIsFollowedToWhereItLeads) {
  // expert.yaml -> sub/hop -> ../../outside/expert.yaml: each hop looks local on its own.
  CopySkill("scripted-aloha-transfer-cube", {"rskill.yaml"});
  fs::copy_file(kSkills / "scripted-aloha-transfer-cube" / "expert.yaml", outside_ / "expert.yaml");
  fs::create_directories(skill_ / "sub");
  fs::create_symlink("sub/hop", skill_ / "expert.yaml");
  fs::create_symlink("../../outside/expert.yaml", skill_ / "sub" / "hop");
  const auto before = Snapshot(outside_);
  const CliRun r = Rsim({"run", "--skill", skill_.string(), "--episodes", "1"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, AllOf(HasSubstr("weights_uri: resolves outside the skill folder"),
                           HasSubstr("-> " + fs::canonical(outside_ / "expert.yaml").string())));
  ExpectOutsideUnchanged(before);
}

// The other side: links that stay inside are followed, and a skill named by a path relative to
// the working directory resolves its files against its own folder.
TEST_F(UntrustedSkillTest, LinksThatStayInsideAreFineForASkillGivenByARelativePath) {
  CopySkill("scripted-aloha-transfer-cube", {"rskill.yaml"});
  fs::create_directories(skill_ / "params");
  fs::copy_file(kSkills / "scripted-aloha-transfer-cube" / "expert.yaml",
                skill_ / "params" / "expert.yaml");
  fs::create_symlink("params/expert.yaml", skill_ / "expert.yaml");
  const fs::path relative = fs::relative(skill_, fs::current_path());
  ASSERT_FALSE(relative.is_absolute());
  const CliRun r = Rsim({"run", "--skill", relative.string(), "--episodes", "1"});
  EXPECT_EQ(r.code, kExitOk) << r.err;
}

// Hard to see: the eval/ folder is real, but the record file in it is a link out. A plain
// rename would replace the link harmlessly; rsim refuses it all the same, before the run.
TEST_F(UntrustedSkillTest, ARecordFileThatIsALinkOutIsRefused) {
  CopySkill("scripted-aloha-transfer-cube", {"rskill.yaml", "expert.yaml"});
  fs::create_directories(skill_ / "eval");
  std::ofstream(outside_ / "record.json") << "{}\n";
  fs::create_symlink(outside_ / "record.json", skill_ / "eval" / "rsim_aloha_transfer_cube.json");
  const auto before = Snapshot(outside_);
  const CliRun r = Rsim({"eval", "--skill", skill_.string(), "--suite", "rsim_aloha_transfer_cube",
                         "--record", "--out", (base_ / "run").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, AllOf(HasSubstr("eval/rsim_aloha_transfer_cube.json"),
                           HasSubstr("-> " + fs::canonical(outside_ / "record.json").string())));
  ExpectOutsideUnchanged(before);
}

// Hard to see: a named pipe in place of the weights. Opening a FIFO for reading blocks until a
// writer appears, so a plain open() would hang the run forever; rsim inspects it first.
TEST_F(UntrustedSkillTest, ANamedPipeInPlaceOfTheWeightsIsRefusedWithoutHanging) {
  CopySkill("scripted-aloha-transfer-cube", {"rskill.yaml"});
  ASSERT_EQ(::mkfifo((skill_ / "expert.yaml").c_str(), 0644), 0);
  const CliRun r = Rsim({"run", "--skill", skill_.string(), "--episodes", "1"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err,
              AllOf(HasSubstr("weights_uri: not a regular file"), HasSubstr("is a named pipe")));
}

// Hard to see: a cube texture's faces are `fileright=`, `fileleft=`, ... not `file=`. A custom
// scene's face that links out must be refused like any other file reference.
TEST_F(UntrustedSkillTest, ACustomScenesCubeTextureFaceThatLinksOutIsRefused) {
  const fs::path custom = fs::path(RSIM_TESTDATA_DIR) / "custom";
  const fs::path rig = base_ / "rig";
  fs::create_directories(rig / "faces");
  fs::copy_file(custom / "arm_robot.yaml", rig / "arm_robot.yaml");
  std::string xml = ReadText(custom / "arm.xml");
  xml.replace(xml.find("<worldbody>"), 11,
              "<asset><texture name=\"sky\" type=\"skybox\" fileright=\"faces/right.png\" "
              "fileleft=\"faces/right.png\" fileup=\"faces/right.png\" "
              "filedown=\"faces/right.png\" filefront=\"faces/right.png\" "
              "fileback=\"faces/right.png\"/></asset>\n  <worldbody>");
  std::ofstream(rig / "arm.xml") << xml;
  std::ofstream(outside_ / "right.png") << "not a picture of yours\n";
  fs::create_symlink(outside_ / "right.png", rig / "faces" / "right.png");
  const CliRun r = Rsim({"check", "--skill", (custom / "fits.rskill.yaml").string(), "--scene",
                         (rig / "arm.xml").string(), "--robot", (rig / "arm_robot.yaml").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, AllOf(HasSubstr((rig / "arm.xml").string() + ":"), HasSubstr(": fileright"),
                           HasSubstr("resolves outside the scene folder"),
                           HasSubstr("-> " + fs::canonical(outside_ / "right.png").string())));
}

// The same custom scene with its faces inside the folder loads: the check refuses links out,
// not textures.
TEST_F(UntrustedSkillTest, ACustomSceneWhoseFilesStayInsideStillLoads) {
  const fs::path custom = fs::path(RSIM_TESTDATA_DIR) / "custom";
  const fs::path rig = base_ / "rig";
  fs::create_directories(rig);
  fs::copy_file(custom / "arm_robot.yaml", rig / "arm_robot.yaml");
  fs::copy_file(custom / "arm.xml", rig / "real_arm.xml");
  fs::create_symlink("real_arm.xml", rig / "arm.xml");
  const CliRun r = Rsim({"check", "--skill", (custom / "fits.rskill.yaml").string(), "--scene",
                         (rig / "arm.xml").string(), "--robot", (rig / "arm_robot.yaml").string()});
  EXPECT_EQ(r.code, kExitOk) << r.err << r.out;
}

}  // namespace
}  // namespace rsim::eval
