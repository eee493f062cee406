#include "eval/gate_command.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "eval/check_command.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "eval/eval_command.h"
#include "eval/results.h"
#include "eval/session.h"
#include "eval/writeback.h"
#include "manifest/manifest.h"
#include "manifest/suite.h"
#include "manifest/vocabulary.h"
#include "sim/mujoco_errors.h"
#include "sim/task.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

// One call to the served policy on each embodiment: an episode of one control step, whose
// outcome says whether the reply fits the bound action groups (action_invalid names the shape).
void RemoteProbeCases(const Workspace& ws, const GateOptions& options, const fs::path& file,
                      const std::string& skill, const std::vector<std::string>& embodiments,
                      std::vector<GateCase>& cases) {
  for (const auto& e : embodiments) {
    GateCase c{skill, "static: remote probe on " + e, true, false, ""};
    try {
      SessionOptions so;
      so.skill = file.string();
      so.embodiment = e;
      so.policy = options.policy;
      so.policy_mapping = options.policy_mapping;
      so.max_steps = 1;
      const std::unique_ptr<Session> session = Session::Open(ws, so);
      if (session->remote() == nullptr) {
        ThrowInputError("--probe-remote", "the policy is not served",
                        "--policy ws://HOST:PORT, or policy_extras.server in the manifest");
      }
      Worker worker(*session);
      const EpisodeResult r = worker.Run(0);
      c.passed = r.outcome == Outcome::kCompleted;
      c.message = session->remote()->url.text + " (metadata " + session->remote_metadata() + "): " +
                  (c.passed ? "one call, its chunk fits " +
                                  std::to_string(session->actions().dim()) + " bound actions"
                            : std::string(OutcomeName(r.outcome)) + ": " + r.detail);
    } catch (const Error& err) {
      c.passed = false;
      c.message = err.what();
    }
    cases.push_back(c);
  }
}

void StaticCases(const Workspace& ws, const GateOptions& options, const fs::path& file,
                 std::vector<GateCase>& cases) {
  const std::string skill = file.parent_path().filename().string();
  manifest::LoadedManifest loaded;
  try {
    loaded = manifest::LoadManifest(file, ws.ManifestContext());
    cases.push_back({skill, "static: manifest valid", true, false, ""});
  } catch (const InputError& e) {
    cases.push_back({skill, "static: manifest valid", false, false, e.what()});
    return;
  }
  std::vector<std::string> embodiments;
  const auto& registered = ws.embodiments().names();
  for (const auto& tag : loaded.manifest.embodiment_tags) {
    if (std::find(registered.begin(), registered.end(), tag) != registered.end()) {
      embodiments.push_back(tag);
    }
  }
  if (embodiments.empty()) {
    cases.push_back({skill, "static: embodiment resolved", false, false,
                     "no rsim scene for embodiment tags [" +
                         JoinChoices(loaded.manifest.embodiment_tags) + "]"});
    return;
  }
  cases.push_back({skill, "static: embodiment resolved", true, false, JoinChoices(embodiments)});
  // Where the skill is checked on each embodiment: its robot file, or, when the tasks the skill is
  // evaluated on bring their own (a reference task's robot, Meta-World's Sawyer), one of those
  // tasks per robot file they bring.
  std::vector<std::pair<std::string, std::string>> targets;  // {embodiment, task or ""}
  for (const auto& e : embodiments) {
    std::vector<fs::path> robots;
    for (const std::string& task : loaded.manifest.evaluated_tasks) {
      const fs::path spec_file = ws.EmbodimentDir(e) / task / "task.yaml";
      if (!fs::is_regular_file(spec_file)) continue;
      const fs::path robot = sim::LoadTaskSpec(spec_file).robot_file;
      if (robot == (ws.EmbodimentDir(e) / "robot.yaml").lexically_normal()) continue;
      if (std::find(robots.begin(), robots.end(), robot) != robots.end()) continue;
      robots.push_back(robot);
      targets.emplace_back(e, task);
    }
    if (robots.empty()) targets.emplace_back(e, "");
  }
  for (const auto& [e, task] : targets) {
    CheckOptions check;
    check.skill = file.string();
    check.embodiment = e;
    check.task = task;
    GateCase c{skill,
               "static: compatibility on " + e + (task.empty() ? "" : " (task " + task + ")"), true,
               false, ""};
    try {
      const manifest::CompatibilityReport report = RunCheck(ws, check);
      c.passed = report.ok();
      if (!c.passed) {
        for (const manifest::Check* f : report.failures()) {
          c.message += f->subject + ": " + f->what + "; expected " + f->expected + "; found " +
                       f->found + "\n";
        }
      }
    } catch (const Error& err) {
      c.passed = false;
      c.message = err.what();
    }
    cases.push_back(c);
  }
  if (options.probe_remote) RemoteProbeCases(ws, options, file, skill, embodiments, cases);
  if (loaded.manifest.runtime != "onnx") return;
  // The model against the manifest and the scene bindings (feature-keyed inputs, the action
  // chunk's shape), then compiled: any op rsim's executor lacks is named here, not mid-run.
  for (const auto& e : embodiments) {
    GateCase c{skill, "static: ONNX I/O contract on " + e, true, false, ""};
    try {
      SessionOptions so;
      so.skill = file.string();
      so.embodiment = e;
      // The in-process export by name, so a skill that also declares a server is not served.
      so.policy = loaded.manifest.model_family == "diffusion" ? "onnx_diffusion" : "onnx";
      const std::unique_ptr<Session> session = Session::Open(ws, so);
      session->CreatePolicy();
      c.message = loaded.local_weights.filename().string() + " fits; renders " +
                  std::to_string(session->render().width) + "x" +
                  std::to_string(session->render().height);
    } catch (const Error& err) {
      c.passed = false;
      c.message = err.what();
    }
    cases.push_back(c);
  }
}

void DynamicCases(const Workspace& ws, const GateOptions& options, const fs::path& file,
                  std::vector<GateCase>& cases) {
  const std::string skill = file.parent_path().filename().string();
  for (const std::string& suite_id : RecordedSuites(file)) {
    GateCase c{skill, "dynamic: " + suite_id, true, false, ""};
    try {
      const nlohmann::json recorded = *ReadRecord(file, suite_id);
      EvalOptions eval;
      eval.skill = file.string();
      eval.suite = recorded.at("suite").get<std::string>();
      eval.policy = options.policy;
      eval.policy_mapping = options.policy_mapping;
      eval.jobs = options.jobs;
      eval.episodes = options.episodes;
      eval.renderer = options.renderer;
      eval.progress_bar = false;
      eval.out = (ws.root / "results" / "runs" / ("gate__" + skill + "__" + eval.suite)).string();
      std::ostringstream quiet_out, quiet_err;
      const nlohmann::json fresh = RunEvaluation(ws, eval, quiet_out, quiet_err);
      const SuiteVerdict verdict =
          JudgeAgainstRecord(recorded, fresh, skill, options.policy.empty());
      c.passed = verdict.verdict == Verdict::kPass;
      c.message = verdict.Message();
    } catch (const std::exception& e) {
      c.passed = false;
      c.message = e.what();
    }
    cases.push_back(c);
  }
}

}  // namespace

std::vector<GateCase> RunGate(const Workspace& ws, const GateOptions& options) {
  std::vector<fs::path> files;
  if (options.all) {
    files = ws.SkillManifests();
  } else {
    files.push_back(ws.ResolveSkill(options.skill));
  }
  std::vector<GateCase> cases;
  for (const auto& file : files) {
    StaticCases(ws, options, file, cases);
    if (options.dynamic) DynamicCases(ws, options, file, cases);
  }
  return cases;
}

int GateCommand(const Workspace& ws, const GateOptions& options, std::ostream& out,
                std::ostream& err) {
  if (!options.all && options.skill.empty()) {
    err << "rsim gate: give --skill S or --all\n";
    return kExitBadInput;
  }
  const std::vector<GateCase> cases = RunGate(ws, options);
  int failed = 0;
  for (const auto& c : cases) {
    failed += !c.passed;
    out << (c.passed ? "PASS " : "FAIL ") << c.skill << "  " << c.name;
    if (!c.message.empty())
      out << "  (" << c.message.substr(0, c.message.find_last_not_of('\n') + 1) << ")";
    out << '\n';
  }
  out << cases.size() - failed << " of " << cases.size() << " gate checks passed\n";
  if (!options.junit.empty()) {
    std::ofstream junit(options.junit);
    junit << JunitXml(cases);
    if (!junit) {
      err << "rsim gate: cannot write " << options.junit << '\n';
      return kExitRuntime;
    }
  }
  return failed == 0 ? kExitOk : kExitGateFailed;
}

void AddGateFlags(CLI::App& c, GateOptions& o) {
  c.add_option("--skill", o.skill, "One skill");
  c.add_flag("--all", o.all, "Every skill under rskills/");
  c.add_flag("--dynamic", o.dynamic,
             "Re-run each recorded suite on the same seeds and test for a real drop");
  c.add_option("--episodes", o.episodes, "Dynamic: the first N episodes of each suite");
  c.add_option("--policy", o.policy,
               "Dynamic: a candidate policy in place of the skill's own (a registered one, or "
               "ws://HOST:PORT); with --probe-remote, the server to probe");
  AddPolicyMappingOption(c, o.policy_mapping);
  c.add_flag("--probe-remote", o.probe_remote,
             "Static: one call to the served policy (--policy ws://HOST:PORT or the manifest's "
             "server), its reply checked against the bound action groups");
  c.add_option("--jobs", o.jobs, "Worker threads")->capture_default_str();
  c.add_option("--junit", o.junit, "Write JUnit XML");
}

}  // namespace rsim::eval
