// rsim nightly on a private workspace: one scripted skill, one short suite. It says which suite
// run it is on and shows the episodes as rsim eval does, and it writes its three pages. Its
// verdict on a recorded suite is rsim gate --dynamic's, word for word, for both kinds of score.

#include "eval/nightly_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "eval/cli.h"
#include "eval/eval_command.h"
#include "eval/gate_command.h"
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
  // Only the short suite exists here: drop the records and scores of the in-tree suites.
  rsim::testing::CopySkillWithoutRecords("scripted-aloha-transfer-cube", root);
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

// The text between `marker` and the end of its line, less the closing parenthesis.
std::string VerdictAfter(const std::string& text, const std::string& marker) {
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) return "(no '" + marker + "' in: " + text + ")";
  const std::size_t begin = at + marker.size();
  std::size_t end = text.find('\n', begin);
  if (end == std::string::npos) end = text.size();
  if (end > begin && text[end - 1] == ')') --end;
  return text.substr(begin, end - begin);
}

struct SharedVerdictCase {
  const char* skill;  // in-tree skill folder
  const char* suite;  // its short suite, written below
  const char* statistic;
};

class SharedVerdictTest : public ::testing::TestWithParam<SharedVerdictCase> {};

TEST_P(SharedVerdictTest, NightlyAndGatePrintTheSameVerdictOnARecordedSuite) {
  const SharedVerdictCase& c = GetParam();
  const fs::path root = rsim::testing::MakeTempWorkspace("rsim_shared_verdict", false);
  const std::string suite = c.suite;
  if (suite == "rsim_short_pusht") {
    std::ofstream(root / "eval" / "suites" / "rsim_short_pusht.yaml")
        << "id: rsim_short_pusht\ndescription: Short PushT suite, coverage-scored.\nembodiment: "
           "pusht\n"
           "tasks: [push_t]\nepisodes: 3\nbase_seed: 1000\nmax_steps: 120\n"
           "score: avg_max_reward\nrender: {width: 96, height: 96, shadows: false, "
           "msaa_samples: 0}\n";
  } else {
    std::ofstream(root / "eval" / "suites" / "rsim_short_transfer.yaml")
        << "id: rsim_short_transfer\ndescription: Short transfer-cube suite.\nembodiment: aloha\n"
           "tasks: [transfer_cube]\nepisodes: 3\nbase_seed: 2000\n";
  }
  rsim::testing::CopySkillWithoutRecords(c.skill, root);
  Workspace ws;
  ws.root = root;
  std::ostringstream record_out, record_err;
  RunEvaluation(
      ws, {.skill = "skill", .suite = suite, .jobs = 2, .record = true, .progress_bar = false},
      record_out, record_err);

  const NightlyOptions nightly{
      .out = (root / "results" / "nightly" / "night").string(), .jobs = 2, .videos = false};
  std::ostringstream nightly_out, nightly_err;
  EXPECT_EQ(NightlyCommand(ws, nightly, nightly_out, nightly_err), kExitOk) << nightly_err.str();
  GateOptions gate{.skill = "skill", .dynamic = true, .jobs = 2};
  std::ostringstream gate_out, gate_err;
  EXPECT_EQ(GateCommand(ws, gate, gate_out, gate_err), kExitOk) << gate_err.str();

  const std::string from_nightly = VerdictAfter(nightly_out.str(), "3 episodes (");
  const std::string from_gate = VerdictAfter(gate_out.str(), "dynamic: " + suite + "  (");
  EXPECT_EQ(from_nightly, from_gate);
  EXPECT_THAT(from_gate, HasSubstr(std::string("no real drop (") + c.statistic + "): "));
  fs::remove_all(root);
}

INSTANTIATE_TEST_SUITE_P(
    BothScores, SharedVerdictTest,
    ::testing::Values(SharedVerdictCase{"scripted-aloha-transfer-cube", "rsim_short_transfer",
                                        "exact McNemar + Wilson 95%"},
                      SharedVerdictCase{"diffusion-pusht", "rsim_short_pusht",
                                        "exact sign test on per-episode max reward"}),
    [](const auto& param_info) { return std::string(param_info.param.suite); });

}  // namespace
}  // namespace rsim::eval
