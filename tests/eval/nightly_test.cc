// rsim nightly on a private workspace: one scripted skill, one short suite. It says which suite
// run it is on and shows the episodes as rsim eval does, and it writes its three pages.

#include "eval/nightly_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "eval/cli.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(NightlyTest, ShowsProgressPerSuiteAndPerEpisodeAndWritesItsPages) {
  const fs::path root = rsim::testing::MakeTempWorkspace("rsim_nightly_test", false);
  std::ofstream(root / "eval" / "suites" / "rsim_test_transfer.yaml")
      << "id: rsim_test_transfer\ndescription: Short transfer-cube suite for tests.\n"
         "embodiment: aloha\ntasks: [transfer_cube]\nepisodes: 3\nbase_seed: 2000\n";
  fs::copy(fs::path(RSIM_SOURCE_DIR) / "rskills" / "scripted-aloha-transfer-cube",
           root / "rskills" / "skill", fs::copy_options::recursive);
  // Only the short suite exists here: drop the records and scores of the in-tree suites.
  fs::remove_all(root / "rskills" / "skill" / "eval");
  const fs::path manifest = root / "rskills" / "skill" / "rskill.yaml";
  std::stringstream text;
  text << std::ifstream(manifest).rdbuf();
  const std::string yaml = text.str();
  ASSERT_NE(yaml.find("benchmarks:"), std::string::npos);
  std::ofstream(manifest) << yaml.substr(0, yaml.find("benchmarks:")) << "benchmarks: {}\n";
  Workspace ws;
  ws.root = root;
  NightlyOptions options;
  options.out = (root / "results" / "nightly" / "night").string();
  options.jobs = 2;
  options.videos = false;
  std::ostringstream out, err;
  const int code = NightlyCommand(ws, options, out, err);
  EXPECT_EQ(code, kExitOk) << out.str() << err.str();
  EXPECT_THAT(err.str(), HasSubstr("nightly [1/1] skill / rsim_test_transfer\n"));
  // Not a terminal: one line per episode, labelled with the suite run.
  EXPECT_THAT(err.str(), HasSubstr("  skill / rsim_test_transfer: episode 3/3: transfer_cube"));
  EXPECT_THAT(out.str(), HasSubstr("skill / rsim_test_transfer: score"));
  for (const char* page : {"summary.json", "summary.md", "index.html"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(options.out) / page)) << page;
  fs::remove_all(root);
}

}  // namespace
}  // namespace rsim::eval
