#include "eval/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "manifest/manifest.h"
#include "manifest/robot_description.h"
#include "manifest/suite.h"

namespace rsim::eval {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

struct CliRun {
  int code;
  std::string out;
  std::string err;
};

CliRun Rsim(std::vector<std::string> args) {
  args.insert(args.begin(), "rsim");
  std::ostringstream out, err;
  const int code = RunCli(args, out, err);
  return {code, out.str(), err.str()};
}

const std::filesystem::path kRoot = RSIM_SOURCE_DIR;

TEST(CliTest, VersionAndHelp) {
  const CliRun version = Rsim({"--version"});
  EXPECT_EQ(version.code, kExitOk);
  EXPECT_THAT(version.out, HasSubstr("rsim 0.1.0"));
  for (const char* command : {"validate", "list", "schema"}) {
    const CliRun help = Rsim({command, "--help"});
    EXPECT_EQ(help.code, kExitOk) << command;
    EXPECT_THAT(help.out, HasSubstr("Usage")) << command;
  }
  EXPECT_EQ(Rsim({}).code, kExitBadInput);
  EXPECT_EQ(Rsim({"frobnicate"}).code, kExitBadInput);
}

// The provenance rsim records (results, bench files, --version) names the commit the binary was
// built from, refreshed at every build: a revision read at configure time named a commit long
// gone. This test runs right after a build of the checked-out tree, as .ci/run does.
TEST(CliTest, VersionNamesTheCommitTheBinaryWasBuiltFrom) {
  const std::string command =
      "git -C '" + kRoot.string() + "' rev-parse --short=12 HEAD 2>/dev/null";
  std::FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char line[64] = {};
  const bool read = std::fgets(line, sizeof(line), pipe) != nullptr;
  pclose(pipe);
  if (!read) GTEST_SKIP() << "the source tree is not a git checkout";
  std::string head(line);
  while (!head.empty() && (head.back() == '\n' || head.back() == '\r')) head.pop_back();
  EXPECT_THAT(Rsim({"--version"}).out, HasSubstr("(git " + head + ")"))
      << "rebuild after committing: the binary predates HEAD";
}

TEST(CliTest, ValidateEveryInTreeFile) {
  const CliRun run = Rsim({"validate"});
  EXPECT_EQ(run.code, kExitOk) << run.err;
  EXPECT_THAT(run.out, AllOf(HasSubstr("rskills/act-aloha/rskill.yaml"), HasSubstr("robot aloha"),
                             HasSubstr("suite rsim_aloha_transfer_cube")));
  EXPECT_THAT(run.out, ::testing::Not(HasSubstr("FAIL")));
}

TEST(CliTest, ValidateReportsEveryErrorAndExitsTwo) {
  const std::string bad = (kRoot / "tests/testdata/bad/string_chunk_size.rskill.yaml").string();
  const CliRun run = Rsim({"validate", bad});
  EXPECT_EQ(run.code, kExitBadInput);
  EXPECT_THAT(run.err, AllOf(HasSubstr(bad + ":3:7: error: name: malformed value; got no-slash"),
                             HasSubstr(bad + ":10:13: error: chunk_size: wrong type; got \"16\"")));
  EXPECT_THAT(run.out, HasSubstr("FAIL " + bad + "  (2 errors)"));
}

TEST(CliTest, ValidateChecksAServedPolicysDeclaration) {
  const std::string bad = (kRoot / "tests/testdata/bad/http_policy_server.rskill.yaml").string();
  const CliRun run = Rsim({"validate", bad});
  EXPECT_EQ(run.code, kExitBadInput);
  EXPECT_THAT(run.err,
              AllOf(HasSubstr(bad + ":13:17: error: policy_extras.server.url: malformed value; "
                                    "got \"http://gpu-box:8000\"; expected a ws://HOST:PORT URL"),
                    HasSubstr(bad + ":13:40: error: policy_extras.server.mappng: unknown key "
                                    "'mappng'; expected one of mapping or url; did you mean "
                                    "'mapping'?")));
}

TEST(CliTest, ExplainShowsDerivedFields) {
  const CliRun run =
      Rsim({"validate", "--explain", (kRoot / "rskills/act-aloha/rskill.yaml").string()});
  EXPECT_EQ(run.code, kExitOk) << run.err;
  EXPECT_THAT(run.out, AllOf(HasSubstr("\"is_commercial_use_allowed\": true"),
                             HasSubstr("from the robot's group")));
}

TEST(CliTest, ListSkillsEmbodimentsSuites) {
  const CliRun skills = Rsim({"list", "skills"});
  EXPECT_EQ(skills.code, kExitOk);
  EXPECT_THAT(skills.out, AllOf(HasSubstr("act-aloha"), HasSubstr("diffusion-pusht"),
                                HasSubstr("smolvla-base")));
  const CliRun embodiments = Rsim({"list", "embodiments"});
  EXPECT_THAT(embodiments.out, AllOf(HasSubstr("aloha"), HasSubstr("google_robot")));
  const CliRun suites = Rsim({"list", "suites"});
  EXPECT_THAT(suites.out, HasSubstr("rsim_aloha_transfer_cube"));
  EXPECT_EQ(Rsim({"list", "things"}).code, kExitBadInput);
}

// The exported schemas are committed; a change to the parser that changes them must come with
// the regenerated files (`rsim schema <what> > manifest/schema/<what>.schema.json`).
TEST(CliTest, SchemasMatchCommittedCopies) {
  for (const char* what : {"manifest", "robot", "suite"}) {
    const CliRun run = Rsim({"schema", what});
    ASSERT_EQ(run.code, kExitOk);
    std::ifstream in(kRoot / "manifest" / "schema" / (std::string(what) + ".schema.json"));
    std::stringstream committed;
    committed << in.rdbuf();
    EXPECT_EQ(run.out, committed.str())
        << "the " << what << " schema changed; regenerate it with: rsim schema " << what
        << " > manifest/schema/" << what << ".schema.json";
  }
}

}  // namespace
}  // namespace rsim::eval
