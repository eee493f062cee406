// The write path under crashes, in process: a fork()ed child runs one write stage with the
// fault switch set to abort at its N-th step (SetFaultInjection), for every N until the stage
// completes; after each death the parent checks what is on disk. The --record stage must leave
// each of rskill.yaml and the eval JSON byte-identical to its old or its complete new version
// (and a new manifest only beside a new record); the journal must read back as a prefix of the
// episodes appended, a torn last line dropped.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.h"
#include "eval/eval_command.h"
#include "eval/fault_injection.h"
#include "eval/journal.h"
#include "eval/results.h"
#include "eval/writeback.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kRoot = RSIM_SOURCE_DIR;
constexpr std::size_t kChunk = 32;  // small writes: many kill points out of small files

// Runs `stage` in a child that aborts at write step `n`; returns the child's exit code.
int RunChildUntilStep(long n, const std::function<void()>& stage) {
  const pid_t pid = fork();
  if (pid == 0) {
    // Hundreds of "stopping at write step" lines say nothing the parent's checks do not.
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDERR_FILENO);
    SetFaultInjection(n, kChunk);
    try {
      stage();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stage threw: %s\n", e.what());
      ::_exit(3);
    }
    ::_exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

void Put(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

// Temp files a killed writer left behind (name.tmp.PID).
int Leftovers(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    n += e.path().filename().string().find(".tmp.") != std::string::npos;
  }
  return n;
}

class CrashSafetyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsim::testing::MakeTempWorkspace("rsim_crash_test", true);
    std::ofstream(root_ / "eval" / "suites" / "rsim_test_transfer.yaml")
        << "id: rsim_test_transfer\ndescription: Short transfer-cube suite for tests.\n"
           "embodiment: aloha\ntasks: [transfer_cube]\nepisodes: 6\nbase_seed: 2000\nmax_steps: "
           "300\n";
    fs::copy(kRoot / "rskills" / "scripted-aloha-transfer-cube", root_ / "rskills" / "skill",
             fs::copy_options::recursive);
    fs::remove_all(root_ / "rskills" / "skill" / "eval");
    ws_.root = root_;
  }
  void TearDown() override { fs::remove_all(root_); }

  nlohmann::json Eval(const std::string& out) {
    EvalOptions o{.skill = "skill", .suite = "rsim_test_transfer", .out = (root_ / out).string()};
    o.progress_bar = false;
    std::ostringstream sink;
    return RunEvaluation(ws_, o, sink, sink);
  }

  fs::path root_;
  Workspace ws_;
};

TEST_F(CrashSafetyTest, RecordIsOldOrNewAtEveryKillPoint) {
  const fs::path manifest = root_ / "rskills" / "skill" / "rskill.yaml";
  const fs::path record = root_ / "rskills" / "skill" / "eval" / "rsim_test_transfer.json";
  // The old state: an earlier record of 0.5 and its score in the manifest.
  nlohmann::json old_result = Eval("old");
  old_result["summary"]["score"] = 0.5;
  const std::string old_manifest = WithBenchmark(ReadFile(manifest), "rsim_test_transfer", 0.5);
  const std::string old_record = old_result.dump(2) + "\n";
  fs::create_directories(record.parent_path());
  // The new state: a real run, scored 1.0.
  const nlohmann::json result = Eval("new");
  ASSERT_EQ(result["summary"]["score"], 1.0);
  const std::string new_record = result.dump(2) + "\n";
  const std::string new_manifest = WithBenchmark(old_manifest, "rsim_test_transfer", 1.0);
  ASSERT_NE(new_record, old_record);
  ASSERT_NE(new_manifest, old_manifest);

  const auto stage = [&] {
    RecordResult(manifest, ws_.ManifestContext(), "rsim_test_transfer", result);
  };
  long n = 1;
  int record_new_at = 0, manifest_new_at = 0;
  for (;; ++n) {
    Put(manifest, old_manifest);
    Put(record, old_record);
    const int code = RunChildUntilStep(n, stage);
    const std::string m = ReadFile(manifest), r = ReadFile(record);
    if (code == 0) break;
    ASSERT_EQ(code, kExitFaultInjected) << "kill point " << n;
    ASSERT_TRUE(r == old_record || r == new_record)
        << "kill point " << n << ": torn eval JSON (" << r.size() << " bytes)";
    ASSERT_TRUE(m == old_manifest || m == new_manifest)
        << "kill point " << n << ": torn rskill.yaml (" << m.size() << " bytes)";
    ASSERT_FALSE(m == new_manifest && r == old_record)
        << "kill point " << n << ": a score without its record";
    if (r == new_record && record_new_at == 0) record_new_at = static_cast<int>(n);
    if (m == new_manifest && manifest_new_at == 0) manifest_new_at = static_cast<int>(n);
    for (const auto& dir : {manifest.parent_path(), record.parent_path()}) {
      for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(e.path());
      }
    }
  }
  const long kill_points = n - 1;
  EXPECT_GE(kill_points, 200) << "too few kill points to mean much";
  // Both renames happened at some kill point, the record's first.
  EXPECT_GT(record_new_at, 0);
  EXPECT_GT(manifest_new_at, record_new_at);
  EXPECT_EQ(ReadFile(record), new_record);
  EXPECT_EQ(ReadFile(manifest), new_manifest);
  EXPECT_EQ(Leftovers(record.parent_path()), 0);
  std::printf("record write stage: %ld kill points, record new from %d, manifest new from %d\n",
              kill_points, record_new_at, manifest_new_at);
}

TEST_F(CrashSafetyTest, JournalReadsBackAPrefixAtEveryKillPoint) {
  const nlohmann::json result = Eval("run");
  std::vector<EpisodeRecord> episodes;
  for (const auto& e : result["episodes"]) episodes.push_back(EpisodeFromJson(e, "result"));
  ASSERT_EQ(episodes.size(), 6u);
  const nlohmann::json identity = {{"journal", 1}, {"suite", "rsim_test_transfer"}};
  const fs::path dir = root_ / "journal";
  const auto stage = [&] {
    auto journal = Journal::Start(dir, identity);
    for (const auto& e : episodes) journal->Append(e);
  };
  long n = 1;
  std::size_t last = 0;
  int torn = 0;
  for (;; ++n) {
    fs::remove_all(dir);
    const int code = RunChildUntilStep(n, stage);
    if (code == 0) break;
    ASSERT_EQ(code, kExitFaultInjected) << "kill point " << n;
    if (!fs::exists(dir / "journal.jsonl")) continue;  // killed before it was created
    if (fs::file_size(dir / "journal.jsonl") == 0) continue;
    JournalContents contents;
    try {
      contents = ReadJournal(dir / "journal.jsonl");
    } catch (const InputError& e) {
      // Only a torn identity line can make the journal unreadable: nothing was journaled.
      EXPECT_THAT(e.what(), HasSubstr("no identity")) << "kill point " << n;
      continue;
    }
    torn += contents.torn_tail;
    ASSERT_GE(contents.episodes.size(), last) << "kill point " << n << " lost an episode";
    last = contents.episodes.size();
    for (std::size_t i = 0; i < contents.episodes.size(); ++i) {
      EXPECT_EQ(EpisodeToJson(contents.episodes[i]), EpisodeToJson(episodes[i]));
    }
  }
  EXPECT_EQ(ReadJournal(dir / "journal.jsonl").episodes.size(), 6u);
  EXPECT_GT(torn, 50);  // kill points inside a line were exercised
  std::printf("journal: %ld kill points, %d with a torn last line\n", n - 1, torn);
}

// The kill message names the step; a long one (a deep path) is cut to the message buffer, never
// written past it (ASan found the over-read at a path of 273 characters).
TEST(FaultInjectionTest, LongStepNameIsTruncatedNotOverread) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    ::dup2(pipe_fds[1], STDERR_FILENO);
    SetFaultInjection(1, 0);
    WriteStep("rename " + std::string(400, 'x'));
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  std::string message;
  char buffer[1024];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof(buffer))) > 0;) message.append(buffer, n);
  ::close(pipe_fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kExitFaultInjected);
  EXPECT_THAT(message, ::testing::StartsWith("rsim: fault injection: stopping at write step "));
  EXPECT_EQ(message.size(), 255u);
  EXPECT_EQ(message.find('\0'), std::string::npos);
}

TEST(JournalTest, MalformedLineInTheMiddleIsAnErrorWithItsLine) {
  const fs::path dir = rsim::testing::UniqueTempPath("rsim_journal_middle");
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "journal.jsonl") << "{\"journal\":1}\n{\"task\": oops\n{\"journal\":1}\n";
  try {
    ReadJournal(dir / "journal.jsonl");
    ADD_FAILURE() << "a corrupt middle line was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("journal.jsonl:2:1: error: malformed journal line"));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rsim::eval
