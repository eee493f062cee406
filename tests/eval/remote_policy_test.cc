// Served policies end to end (policies/remote_policy.h): `rsim run|eval --policy ws://...` against
// rsim's own test server (tests/policies/test_policy_server.cc) and against a server built on
// openpi-client's codec (scripts/openpi/serve.py). Each server is started here, on 127.0.0.1 only,
// and stopped by its process id when the test ends, pass or fail. Every fault a server can commit
// is an episode outcome; only a server that is down at the start is an error (exit 4).

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/cli.h"
#include "eval/results.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

const fs::path kRoot = RSIM_SOURCE_DIR;

// A server process: started with its stdout on a pipe, ready once it prints "port N" (waited
// for at most 30 s), killed and reaped by its pid in the destructor.
class ServerProcess {
 public:
  explicit ServerProcess(std::vector<std::string> argv) {
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0) throw std::runtime_error("pipe");
    pid_ = fork();
    if (pid_ == 0) {
      ::dup2(pipe_fds[1], STDOUT_FILENO);
      ::close(pipe_fds[0]);
      std::vector<char*> raw;
      for (auto& a : argv) raw.push_back(a.data());
      raw.push_back(nullptr);
      ::execv(raw[0], raw.data());
      ::_exit(127);
    }
    ::close(pipe_fds[1]);
    std::string line;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (line.find('\n') == std::string::npos && std::chrono::steady_clock::now() < deadline) {
      pollfd p{pipe_fds[0], POLLIN, 0};
      if (poll(&p, 1, 200) <= 0) continue;
      char buffer[64];
      const ssize_t n = ::read(pipe_fds[0], buffer, sizeof(buffer));
      if (n <= 0) break;
      line.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(pipe_fds[0]);
    if (line.starts_with("port ")) port_ = std::stoi(line.substr(5));
  }
  ~ServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  std::string url() const { return "ws://127.0.0.1:" + std::to_string(port_); }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

ServerProcess TestServer(const std::string& mode, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv = {RSIM_TEST_POLICY_SERVER, "--mode", mode};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return ServerProcess(argv);
}

struct CliRun {
  int code;
  std::string out, err;
  nlohmann::json result;
};

// `rsim run` on the ALOHA transfer-cube task, its result JSON read back.
CliRun RunAloha(const std::string& policy, int episodes, std::vector<std::string> extra = {}) {
  const fs::path json = rsim::testing::UniqueTempPath("rsim_remote") += ".json";
  std::vector<std::string> args = {
      "rsim",          "run",        "--embodiment", "aloha",      "--task",
      "transfer_cube", "--policy",   policy,         "--episodes", std::to_string(episodes),
      "--json",        json.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  std::ostringstream out, err;
  CliRun run{RunCli(args, out, err), out.str(), err.str(), {}};
  if (fs::exists(json)) {
    run.result = ReadJsonFile(json);
    fs::remove(json);
  }
  return run;
}

std::vector<std::string> Column(const nlohmann::json& result, const std::string& field) {
  std::vector<std::string> values;
  for (const auto& e : result["episodes"]) {
    values.push_back(e[field].is_string() ? e[field].get<std::string>() : e[field].dump());
  }
  return values;
}

TEST(RemotePolicyTest, OverTheWireEqualsInProcessBitForBit) {
  ServerProcess server = TestServer("hold");
  ASSERT_GT(server.port(), 0);
  const CliRun local = RunAloha("hold", 2, {"--max-steps", "60"});
  const CliRun remote = RunAloha(server.url(), 2, {"--max-steps", "60"});
  ASSERT_EQ(local.code, kExitOk) << local.err;
  ASSERT_EQ(remote.code, kExitOk) << remote.err;
  EXPECT_EQ(Column(remote.result, "outcome"), (std::vector<std::string>{"completed", "completed"}));
  EXPECT_EQ(Column(remote.result, "digest"), Column(local.result, "digest"));
  EXPECT_EQ(remote.result["policy"], "remote");
}

TEST(RemotePolicyTest, RepliesOfTheWrongShapeOrTypeAreActionInvalidNamingTheShape) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"wrong_dim", "reply 'actions' is float32[10, 7]; expected a float chunk [chunk >= 1, 14]"},
      {"flat", "reply 'actions' is float64[14]; expected a float chunk"},
      {"strings", "reply 'actions' is <U4[16]; expected a float chunk"},
      {"nan", "policy returned a NaN or infinite action at step 0"},
  };
  for (const auto& [mode, detail] : cases) {
    ServerProcess server = TestServer(mode);
    const CliRun run = RunAloha(server.url(), 2);
    ASSERT_EQ(run.code, kExitOk) << mode << ": " << run.err;
    EXPECT_EQ(Column(run.result, "outcome"),
              (std::vector<std::string>{"action_invalid", "action_invalid"}))
        << mode;
    EXPECT_THAT(run.result["episodes"][0]["detail"].get<std::string>(), HasSubstr(detail)) << mode;
    EXPECT_EQ(run.result["episodes"][0]["steps"], 0) << mode << ": no control may be applied";
  }
}

TEST(RemotePolicyTest, ServerFaultsArePolicyErrorsAndTheNextEpisodeReconnects) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"text_error"},
       "policy: the server replied with an error: Traceback (most recent call last):"},
      {{"garbage"}, "the server's reply is not a msgpack-numpy message"},
      {{"huge", "--huge-mb", "70"}, "larger than the limit of 67108864 bytes"},
      {{"die_after", "--count", "5"}, "ws://127.0.0.1:"},
  };
  for (const auto& [mode, detail] : cases) {
    ServerProcess server = TestServer(mode[0], {mode.begin() + 1, mode.end()});
    const CliRun run = RunAloha(server.url(), 2);
    ASSERT_EQ(run.code, kExitOk) << mode[0] << ": " << run.err;
    EXPECT_EQ(Column(run.result, "outcome"),
              (std::vector<std::string>{"policy_error", "policy_error"}))
        << mode[0];
    for (int e = 0; e < 2; ++e) {
      EXPECT_THAT(run.result["episodes"][e]["detail"].get<std::string>(), HasSubstr(detail))
          << mode[0] << " episode " << e;
    }
    if (mode[0] == "die_after") {  // each episode got its 5 replies on its own connection
      EXPECT_EQ(Column(run.result, "steps"), (std::vector<std::string>{"5", "5"}));
    }
  }
}

TEST(RemotePolicyTest, AServerDownAtTheStartIsOneClearErrorBeforeAnyEpisode) {
  int port = 0;
  {
    ServerProcess gone = TestServer("hold");
    port = gone.port();
  }  // killed: nothing listens there now
  const CliRun run = RunAloha("ws://127.0.0.1:" + std::to_string(port), 1);
  EXPECT_EQ(run.code, kExitRuntime);
  EXPECT_THAT(run.err, HasSubstr("ws://127.0.0.1:" + std::to_string(port) +
                                 ": cannot connect: Connection refused (is the policy server "
                                 "running?)"));
  EXPECT_TRUE(run.result.is_null()) << "no result may be written";
  const CliRun bad = RunAloha("ws://127.0.0.1:notaport", 1);
  EXPECT_EQ(bad.code, kExitBadInput);
  EXPECT_THAT(bad.err, HasSubstr("the port is not a number from 1 to 65535"));
}

// A skill that declares its server (policy_extras.server) runs it as its own policy, and a suite
// over a deterministic server gives the same episodes for any --jobs (one connection per worker).
// A workspace holding `skill`, a copy of scripted-aloha-transfer-cube whose manifest declares
// the server at `url` (policy_extras.server), and a 3-episode, 30-step suite rsim_test_remote;
// RSIM_ROOT points at it while the object lives.
class ServedSkillWorkspace {
 public:
  explicit ServedSkillWorkspace(const std::string& url)
      : root_(rsim::testing::MakeTempWorkspace("rsim_remote_skill", true)) {
    rsim::testing::CopySkillWithoutRecords("scripted-aloha-transfer-cube", root_);
    const fs::path manifest = root_ / "rskills" / "skill" / "rskill.yaml";
    std::stringstream text;
    text << std::ifstream(manifest).rdbuf();
    std::string yaml = text.str();
    const std::string own = "  rsim_policy: scripted_transfer_cube";
    yaml.replace(yaml.find(own), own.size(),
                 "  server: {url: \"" + url + "\", mapping: aloha_sim}");
    std::ofstream(manifest) << yaml;
    std::ofstream(root_ / "eval" / "suites" / "rsim_test_remote.yaml")
        << "id: rsim_test_remote\ndescription: A short transfer-cube suite for tests.\n"
           "embodiment: aloha\ntasks: [transfer_cube]\nepisodes: 3\nbase_seed: 1000\n"
           "max_steps: 30\n";
    const char* previous = std::getenv("RSIM_ROOT");
    saved_root_ = previous ? previous : "";
    setenv("RSIM_ROOT", root_.c_str(), 1);
  }
  ~ServedSkillWorkspace() {
    setenv("RSIM_ROOT", saved_root_.c_str(), 1);
    fs::remove_all(root_);
  }
  const fs::path& root() const { return root_; }

 private:
  fs::path root_;
  std::string saved_root_;
};

CliRun Cli(std::vector<std::string> args) {
  args.insert(args.begin(), "rsim");
  std::ostringstream out, err;
  return {RunCli(args, out, err), out.str(), err.str(), {}};
}

// A skill that declares its server runs it as its own policy, and a suite over a deterministic
// server gives the same episodes for any --jobs (one connection per worker).
TEST(RemotePolicyTest, ASkillsDeclaredServerRunsAsItsOwnPolicyAndJobsDoNotMatter) {
  ServerProcess server = TestServer("hold");
  const ServedSkillWorkspace ws(server.url());
  std::vector<std::vector<std::string>> digests;
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = ws.root() / (std::string("jobs") + jobs);
    const CliRun run = Cli({"eval", "--skill", "skill", "--suite", "rsim_test_remote", "--jobs",
                            jobs, "--out", out.string()});
    ASSERT_EQ(run.code, kExitOk) << run.err;
    const nlohmann::json result = ReadJsonFile(out / "result.json");
    EXPECT_EQ(result["policy"], "remote");
    EXPECT_TRUE(result["policy_is_skills_own"].get<bool>());
    EXPECT_EQ(Column(result, "outcome"),
              (std::vector<std::string>{"completed", "completed", "completed"}));
    digests.push_back(Column(result, "digest"));
  }
  EXPECT_EQ(digests[0], digests[1]);
}

// `rsim gate --probe-remote` fails statically on what the server emits; a plain gate never
// contacts the server (here: none is running).
TEST(RemotePolicyTest, ProbeRemoteGatesOnTheReplyAndPlainGatesNeedNoServer) {
  {
    ServerProcess wrong = TestServer("wrong_dim");
    const ServedSkillWorkspace ws(wrong.url());
    const CliRun probe = Cli({"gate", "--skill", "skill", "--probe-remote"});
    EXPECT_EQ(probe.code, kExitGateFailed);
    EXPECT_THAT(probe.out, HasSubstr("FAIL skill  static: remote probe on aloha  (" + wrong.url() +
                                     " (metadata {}): action_invalid: policy: "
                                     "reply 'actions' is float32[10, 7]"));
  }
  ServerProcess hold = TestServer("hold");
  {
    const ServedSkillWorkspace ws(hold.url());
    const CliRun probe = Cli({"gate", "--skill", "skill", "--probe-remote"});
    EXPECT_EQ(probe.code, kExitOk) << probe.out;
    EXPECT_THAT(probe.out, HasSubstr("PASS skill  static: remote probe on aloha  (" + hold.url() +
                                     " (metadata {}): one call, its chunk fits 14"));
  }
  const ServedSkillWorkspace ws("ws://127.0.0.1:9");  // the discard port: nothing serves there
  const CliRun plain = Cli({"gate", "--skill", "skill"});
  EXPECT_EQ(plain.code, kExitOk) << plain.out;
  EXPECT_THAT(plain.out, Not(HasSubstr("remote probe")));
}

// The `rsim` mapping sends what the in-process policy sees: each required camera as rendered (the
// skill's 128x96, not resized), the state and the prompt.
TEST(RemotePolicyTest, TheRsimMappingSendsTheFramesAsRendered) {
  ServerProcess describe = TestServer("describe");
  const fs::path json = rsim::testing::UniqueTempPath("rsim_remote_rsim") += ".json";
  const CliRun run = Cli({"run", "--skill", "act-aloha", "--policy", describe.url(),
                          "--policy-mapping", "rsim", "--max-steps", "2", "--json", json.string()});
  ASSERT_EQ(run.code, kExitOk) << run.err;
  const nlohmann::json result = ReadJsonFile(json);
  fs::remove(json);
  EXPECT_EQ(result["episodes"][0]["outcome"], "policy_error");
  EXPECT_THAT(result["episodes"][0]["detail"].get<std::string>(),
              HasSubstr("KeyError: the test server got observation/images/top uint8[96, 128, 3]; "
                        "observation/state float64[14]; prompt str"));
  const CliRun unknown = Cli({"run", "--skill", "act-aloha", "--policy", describe.url(),
                              "--policy-mapping", "rsim_raw", "--max-steps", "2"});
  EXPECT_EQ(unknown.code, kExitBadInput);
  EXPECT_THAT(unknown.err, AllOf(HasSubstr("--policy-mapping"), HasSubstr("rsim_raw"),
                                 HasSubstr("aloha_sim, libero or rsim")));
}

// A nightly can stand a served candidate in for named skills; a skill whose declared server is
// down is tonight's entry for it, not the end of the night.
TEST(RemotePolicyTest, NightlyServesNamedSkillsAndOutlivesAServerThatIsDown) {
  ServerProcess hold = TestServer("hold");
  const ServedSkillWorkspace ws("ws://127.0.0.1:9");  // declared server: nothing serves there
  for (const auto& e : fs::directory_iterator(ws.root() / "eval" / "suites")) {
    if (e.path().stem() != "rsim_test_remote") fs::remove(e.path());
  }
  const CliRun served = Cli({"nightly", "--out", (ws.root() / "served").string(), "--skill",
                             "skill", "--policy", hold.url(), "--no-videos"});
  EXPECT_EQ(served.code, kExitOk) << served.err;
  EXPECT_THAT(served.out, HasSubstr("ok   skill / rsim_test_remote: score"));
  const nlohmann::json result =
      ReadJsonFile(ws.root() / "served" / "skill" / "rsim_test_remote" / "result.json");
  EXPECT_EQ(result["policy"], "remote");
  EXPECT_EQ(Column(result, "outcome"),
            (std::vector<std::string>{"completed", "completed", "completed"}));

  const CliRun down = Cli({"nightly", "--out", (ws.root() / "down").string(), "--no-videos"});
  EXPECT_EQ(down.code, kExitGateFailed) << down.err;
  EXPECT_THAT(down.err, AllOf(HasSubstr("could not run: "), HasSubstr("ws://127.0.0.1:9")));
  EXPECT_TRUE(fs::exists(ws.root() / "down" / "index.html"));

  const CliRun unnamed =
      Cli({"nightly", "--out", (ws.root() / "x").string(), "--policy", hold.url(), "--no-videos"});
  EXPECT_EQ(unnamed.code, kExitBadInput);
  EXPECT_THAT(unnamed.err, AllOf(HasSubstr("--policy"), HasSubstr("--skill NAME")));
}

// openpi-client's own codec and the websockets library on the other end.
TEST(RemotePolicyTest, AgainstAServerOnOpenpiClientsCodec) {
  const fs::path python = kRoot / ".venv-openpi" / "bin" / "python";
  if (!fs::exists(python)) {
    GTEST_SKIP() << "no .venv-openpi: run bash scripts/openpi/setup_venv.sh for this test";
  }
  ServerProcess hold(
      {python.string(), (kRoot / "scripts/openpi/serve.py").string(), "--policy", "hold"});
  ASSERT_GT(hold.port(), 0);
  const CliRun local = RunAloha("hold", 2, {"--max-steps", "60"});
  const CliRun remote = RunAloha(hold.url(), 2, {"--max-steps", "60"});
  ASSERT_EQ(remote.code, kExitOk) << remote.err;
  EXPECT_EQ(Column(remote.result, "outcome"), (std::vector<std::string>{"completed", "completed"}));
  EXPECT_EQ(Column(remote.result, "digest"), Column(local.result, "digest"));
  ServerProcess wrong(
      {python.string(), (kRoot / "scripts/openpi/serve.py").string(), "--policy", "wrong_dim"});
  const CliRun invalid = RunAloha(wrong.url(), 1);
  ASSERT_EQ(invalid.code, kExitOk) << invalid.err;
  EXPECT_EQ(invalid.result["episodes"][0]["outcome"], "action_invalid");
  EXPECT_THAT(invalid.result["episodes"][0]["detail"].get<std::string>(),
              HasSubstr("float32[10, 7]"));
}

// The skill's own export served by onnxruntime (serve.py --policy onnx) on the `rsim` mapping:
// the whole equivalence path runs (scripts/openpi/equivalence.sh times it over a full suite).
TEST(RemotePolicyTest, TheSkillsExportServedByOnnxruntimeRunsItsEpisodes) {
  const fs::path python = kRoot / ".venv-openpi" / "bin" / "python";
  if (!fs::exists(python)) {
    GTEST_SKIP() << "no .venv-openpi: run bash scripts/openpi/setup_venv.sh for this test";
  }
  ServerProcess onnx({python.string(), (kRoot / "scripts/openpi/serve.py").string(), "--policy",
                      "onnx", "--model", (kRoot / "rskills/act-aloha/act.onnx").string()});
  ASSERT_GT(onnx.port(), 0);
  const fs::path json = rsim::testing::UniqueTempPath("rsim_remote_onnx") += ".json";
  const CliRun run = Cli({"run", "--skill", "act-aloha", "--policy", onnx.url(), "--policy-mapping",
                          "rsim", "--max-steps", "20", "--json", json.string()});
  ASSERT_EQ(run.code, kExitOk) << run.err;
  const nlohmann::json result = ReadJsonFile(json);
  fs::remove(json);
  EXPECT_EQ(result["episodes"][0]["outcome"], "completed")
      << result["episodes"][0].value("detail", "");
}

}  // namespace
}  // namespace rsim::eval
