// A session on a reference task loads the scene its package ships, or refuses before MuJoCo reads
// a file: every file of gym-aloha's assets is checked against embodiments/aloha/
// gym_aloha_assets.sha256, and an error names the list's line, the file, both hashes and the
// command that unpacks the package again.

#include "eval/session.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "eval/results.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

const fs::path kPackage = fs::path(RSIM_SOURCE_DIR) / ".deps/gym_aloha-0.1.5";

class ReferenceSceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kPackage / ".complete")) {
      GTEST_SKIP() << "no " << kPackage << ": run bash scripts/fetch_gym_aloha.sh";
    }
    root_ = rsim::testing::MakeTempWorkspace("rsim_reference_scene", false);
    fs::create_directories(root_ / ".deps");
    fs::copy(kPackage, root_ / ".deps/gym_aloha-0.1.5", fs::copy_options::recursive);
  }
  void TearDown() override {
    if (!root_.empty()) fs::remove_all(root_);
  }

  // Session::Open's error, or "" when it opens.
  std::string OpenError() const {
    SessionOptions options;
    options.embodiment = "aloha";
    options.task = "transfer_cube_gym_aloha";
    options.policy = "scripted";
    try {
      Session::Open(Workspace{root_}, options);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path root_;
};

TEST_F(ReferenceSceneTest, OpensOnThePackagesOwnFilesAndRecordsTheirHashList) {
  EXPECT_EQ(OpenError(), "");
  SessionOptions options;
  options.embodiment = "aloha";
  options.task = "transfer_cube_gym_aloha";
  options.policy = "scripted";
  const auto session = Session::Open(Workspace{root_}, options);
  const nlohmann::json hashes = session->SceneFileHashes();
  EXPECT_EQ(hashes.value("aloha/gym_aloha_assets.sha256", ""),
            Sha256File(fs::path(RSIM_SOURCE_DIR) / "embodiments/aloha/gym_aloha_assets.sha256"))
      << hashes.dump(1);
  EXPECT_TRUE(hashes.contains("../.deps/gym_aloha-0.1.5/assets/bimanual_viperx_transfer_cube.xml"))
      << hashes.dump(1);
}

TEST_F(ReferenceSceneTest, AnIncludedFileThatDiffersIsRefusedNamingItAndBothHashes) {
  const fs::path arm = root_ / ".deps/gym_aloha-0.1.5/assets/vx300s_left.xml";
  const std::string expected = Sha256File(arm);
  std::ofstream(arm, std::ios::app) << "\n<!-- edited -->\n";
  EXPECT_THAT(
      OpenError(),
      AllOf(HasSubstr("gym_aloha_assets.sha256:"), HasSubstr(arm.string()),
            HasSubstr("differs from gym-aloha 0.1.5's"), HasSubstr("expected sha256 " + expected),
            HasSubstr("got " + Sha256File(arm)), HasSubstr("run bash scripts/fetch_gym_aloha.sh")));
}

TEST_F(ReferenceSceneTest, AMissingMeshIsRefusedByName) {
  const fs::path mesh = root_ / ".deps/gym_aloha-0.1.5/assets/vx300s_1_base.stl";
  fs::remove(mesh);
  EXPECT_THAT(OpenError(), AllOf(HasSubstr("gym-aloha 0.1.5 file missing: " + mesh.string()),
                                 HasSubstr("run bash scripts/fetch_gym_aloha.sh")));
}

TEST_F(ReferenceSceneTest, APackageNotUnpackedNamesTheCommandThatUnpacksIt) {
  fs::remove_all(root_ / ".deps");
  EXPECT_THAT(
      OpenError(),
      AllOf(HasSubstr("transfer_cube_gym_aloha/task.yaml:9:"),
            HasSubstr("gym-aloha 0.1.5 is not unpacked; run bash scripts/fetch_gym_aloha.sh"),
            HasSubstr("bimanual_viperx_transfer_cube.xml")));
}

// The hash list itself is checked line by line: a line that is not sha256sum's, or a path that
// leaves the package's folder, is refused at its line.
TEST_F(ReferenceSceneTest, AHashListLineThatIsMalformedOrLeavesThePackageIsRefused) {
  fs::remove(root_ / "embodiments");  // a copy of the embodiments, so the list can be edited
  fs::copy(fs::path(RSIM_SOURCE_DIR) / "embodiments", root_ / "embodiments",
           fs::copy_options::recursive);
  const fs::path list = root_ / "embodiments/aloha/gym_aloha_assets.sha256";
  std::ofstream(list, std::ios::app) << std::string(64, 'a') << "  ../../outside.xml\n"
                                     << "not a hash line\n";
  const std::string error = OpenError();
  EXPECT_THAT(error, AllOf(HasSubstr("gym_aloha_assets.sha256:23:1: error: a listed path leaves "
                                     "the package's folder; got ../../outside.xml"),
                           HasSubstr("gym_aloha_assets.sha256:24:1: error: not a sha256sum line; "
                                     "got not a hash line")));
}

}  // namespace
}  // namespace rsim::eval
