#include "eval/results.h"

#include <fcntl.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <thread>

#include <openssl/evp.h>

#include "core/digest.h"
#include "core/error.h"
#include "eval/build_info.h"
#include "eval/writeback.h"
#include "nn/executor_fingerprint.h"
#include "nn/kernel_path.h"
#include "sim/mujoco_errors.h"
#include "sim/physics_fingerprint.h"

namespace rsim::eval {
namespace {

Outcome OutcomeFromName(const std::string& name, const std::string& file) {
  for (const Outcome o : kAllOutcomes) {
    if (OutcomeName(o) == name) return o;
  }
  Diagnostic d;
  d.file = file;
  d.what = "unknown episode outcome";
  d.got = name;
  d.expected = "completed, diverged, policy_error, action_invalid, sim_error or policy_timeout";
  throw InputError({d});
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

}  // namespace

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

nlohmann::json EpisodeToJson(const EpisodeRecord& rec) {
  const EpisodeResult& r = rec.result;
  std::vector<double> calls = r.policy_call_ms;
  nlohmann::json j = {
      {"task", rec.task},
      {"index", rec.index},
      {"seed", r.seed},
      {"outcome", OutcomeName(r.outcome)},
      {"success", r.success},
      {"success_at_end", r.success_at_end},
      {"max_reward", r.max_reward},
      {"sum_reward", r.sum_reward},
      {"steps", r.steps},
      {"policy_calls", r.policy_calls},
      {"clamped_values", r.clamped_values},
      {"budget_violations", r.budget_violations},
      {"detail", r.detail},
      {"digest", Hex64(r.digest)},
      {"timings_ms",
       {{"physics", r.total.physics_ms},
        {"render", r.total.render_ms},
        {"policy", r.total.policy_ms},
        {"policy_call_p50", Percentile(calls, 0.5)},
        {"policy_call_max", calls.empty() ? 0.0 : *std::max_element(calls.begin(), calls.end())}}}};
  if (!r.reset_draws.is_null()) j["reset_draws"] = r.reset_draws;
  return j;
}

EpisodeRecord EpisodeFromJson(const nlohmann::json& j, const std::string& file) {
  try {
    EpisodeRecord rec;
    rec.task = j.at("task").get<std::string>();
    rec.index = j.at("index").get<int>();
    EpisodeResult& r = rec.result;
    r.seed = j.at("seed").get<std::uint64_t>();
    r.outcome = OutcomeFromName(j.at("outcome").get<std::string>(), file);
    r.success = j.at("success").get<bool>();
    r.success_at_end = j.at("success_at_end").get<bool>();
    r.max_reward = j.at("max_reward").get<double>();
    r.sum_reward = j.at("sum_reward").get<double>();
    r.steps = j.at("steps").get<int>();
    r.policy_calls = j.value("policy_calls", 0);
    r.clamped_values = j.value("clamped_values", std::int64_t{0});
    r.budget_violations = j.value("budget_violations", 0);  // absent from records before it
    r.detail = j.value("detail", "");
    // Records made before digests have none (0 here); replay checks skip those episodes.
    if (j.contains("digest")) r.digest = std::stoull(j["digest"].get<std::string>(), nullptr, 16);
    if (j.contains("reset_draws")) r.reset_draws = j["reset_draws"];
    if (j.contains("timings_ms")) {
      r.total.physics_ms = j["timings_ms"].value("physics", 0.0);
      r.total.render_ms = j["timings_ms"].value("render", 0.0);
      r.total.policy_ms = j["timings_ms"].value("policy", 0.0);
    }
    return rec;
  } catch (const nlohmann::json::exception& e) {
    Diagnostic d;
    d.file = file;
    d.what = std::string("invalid episode record: ") + e.what();
    d.expected = "the run-result format (eval/schema/run_result.schema.json)";
    throw InputError({d});
  }
}

nlohmann::json LatencyToJson(const LatencyLimits& l) {
  const auto finite_or_null = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  return {{"per_chunk_ms", l.budget_ms > 0 ? nlohmann::json(l.budget_ms) : nlohmann::json(nullptr)},
          {"warmup_ms", l.warmup_ms ? nlohmann::json(*l.warmup_ms) : nlohmann::json(nullptr)},
          {"violation_factor", l.violation_factor},
          {"hard_factor", l.hard_factor},
          {"hard_floor_ms", l.hard_floor_ms},
          {"violation_ms", finite_or_null(l.ViolationMs(false))},
          {"first_call_violation_ms", finite_or_null(l.ViolationMs(true))},
          {"hard_limit_ms", l.HardLimitMs(false)},
          {"first_call_hard_limit_ms", l.HardLimitMs(true)}};
}

nlohmann::json Aggregate(const std::vector<EpisodeRecord>& episodes, double wall_s) {
  int successes = 0, at_end = 0;
  double max_reward = 0, sum_reward = 0, physics = 0, render = 0, policy = 0;
  std::int64_t steps = 0;
  std::int64_t violations = 0;
  std::vector<double> step_ms;
  nlohmann::json outcomes = nlohmann::json::object();
  for (const auto& e : episodes) {
    const EpisodeResult& r = e.result;
    successes += r.success;
    at_end += r.success_at_end;
    max_reward += r.max_reward;
    sum_reward += r.sum_reward;
    physics += r.total.physics_ms;
    render += r.total.render_ms;
    policy += r.total.policy_ms;
    steps += r.steps;
    violations += r.budget_violations;
    if (r.steps > 0) {
      step_ms.push_back((r.total.physics_ms + r.total.render_ms + r.total.policy_ms) / r.steps);
    }
    outcomes[std::string(OutcomeName(r.outcome))] =
        outcomes.value(std::string(OutcomeName(r.outcome)), 0) + 1;
  }
  const int n = static_cast<int>(episodes.size());
  const Interval wilson = WilsonInterval(successes, n);
  const double per_step = steps > 0 ? 1.0 / static_cast<double>(steps) : 0.0;
  double mean_step = 0;
  for (double v : step_ms) mean_step += v / static_cast<double>(step_ms.size());
  return {{"episodes", n},
          {"successes", successes},
          {"success_rate", n > 0 ? static_cast<double>(successes) / n : 0.0},
          {"success_rate_wilson95", {wilson.low, wilson.high}},
          {"success_at_end_rate", n > 0 ? static_cast<double>(at_end) / n : 0.0},
          {"avg_max_reward", n > 0 ? max_reward / n : 0.0},
          {"avg_sum_reward", n > 0 ? sum_reward / n : 0.0},
          {"outcomes", outcomes},
          {"budget_violations", violations},
          {"step_ms",
           {{"physics", physics * per_step},
            {"render", render * per_step},
            {"policy", policy * per_step},
            {"episode_mean", mean_step},
            {"episode_p50", Percentile(step_ms, 0.5)},
            {"episode_p99", Percentile(step_ms, 0.99)}}},
          {"wall_s", wall_s},
          {"episodes_per_s", wall_s > 0 ? n / wall_s : 0.0}};
}

nlohmann::json SuiteAggregates(const std::vector<EpisodeRecord>& episodes,
                               const std::vector<std::string>& tasks, double wall_s,
                               const std::string& score_metric) {
  nlohmann::json per_task = nlohmann::json::object();
  double score = 0;
  for (const std::string& task : tasks) {
    std::vector<EpisodeRecord> mine;
    for (const auto& e : episodes) {
      if (e.task == task) mine.push_back(e);
    }
    per_task[task] = Aggregate(mine, 0.0);
    per_task[task].erase("wall_s");
    per_task[task].erase("episodes_per_s");
    score += per_task[task].at(score_metric).get<double>() / static_cast<double>(tasks.size());
  }
  nlohmann::json all = Aggregate(episodes, wall_s);
  all["score"] = score;
  all["score_metric"] = score_metric;
  all["per_task"] = per_task;
  return all;
}

namespace {

std::string Hex(const unsigned char* digest, unsigned int length) {
  std::ostringstream hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(digest[i]);
  }
  return hex.str();
}

}  // namespace

std::string Sha256File(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error("cannot read " + file.string() + " to hash it");
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  char buffer[1 << 16];
  while (in.read(buffer, sizeof(buffer)) || in.gcount() > 0) {
    EVP_DigestUpdate(ctx, buffer, static_cast<std::size_t>(in.gcount()));
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_DigestFinal_ex(ctx, digest, &length);
  EVP_MD_CTX_free(ctx);
  return Hex(digest, length);
}

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr);
  return Hex(digest, length);
}

nlohmann::json BaseProvenance(const std::string& command) {
  utsname uts{};
  uname(&uts);
  char host[256] = "";
  gethostname(host, sizeof(host) - 1);
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"rsim_version", RsimVersion()},
          {"git_revision", BuildRevision()},
          {"mujoco_version", sim::MujocoVersion()},
          {"kernel_path", nn::KernelPathName(nn::ActiveKernelPath())},
          {"fingerprint",
           {{"executor", nn::ExecutorFingerprint()}, {"physics", sim::PhysicsFingerprint()}}},
          {"command", command},
          {"created_utc", stamp},
          {"machine",
           {{"hostname", host},
            {"os", std::string(uts.sysname) + " " + uts.release},
            {"arch", uts.machine},
            {"cpu", CpuModel()},
            {"hardware_threads", std::thread::hardware_concurrency()}}}};
}

void WriteJsonAtomically(const std::filesystem::path& path, const nlohmann::json& j) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  WriteFileAtomically(path, j.dump(2) + "\n");
}

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    Diagnostic d;
    d.file = path.string();
    d.what = "no such file";
    throw InputError({d});
  }
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) {
    Diagnostic d;
    d.file = path.string();
    d.what = "malformed JSON";
    d.expected = "a results file written by rsim";
    throw InputError({d});
  }
  return j;
}

}  // namespace rsim::eval
