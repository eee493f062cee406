#include "eval/cli.h"

#include <CLI/CLI.hpp>

#include <iterator>
#include <sstream>

#include "core/error.h"
#include "eval/bench_command.h"
#include "eval/build_info.h"
#include "eval/check_command.h"
#include "eval/collect_command.h"
#include "eval/command.h"
#include "eval/eval_command.h"
#include "eval/gate_command.h"
#include "eval/inventory_command.h"
#include "eval/nightly_command.h"
#include "eval/policy_command.h"
#include "eval/render_command.h"
#include "eval/replay_command.h"
#include "eval/run_command.h"
#include "eval/session.h"
#include "eval/submit_command.h"
#include "eval/workspace.h"
#include "nn/kernel_path.h"
#include "policies/remote_policy.h"
#include "sim/scene.h"

namespace rsim::eval {
namespace {

// Every subcommand, in the order `rsim --help` lists them: its name, its help line, the function
// that adds its flags and the one that runs it (eval/<name>_command.h).
std::vector<std::unique_ptr<Command>> AllCommands() {
  std::unique_ptr<Command> table[] = {
      MakeCommand("validate",
                  "Validate rSkill manifests, robot files and suite files (default: all in-tree)",
                  AddValidateFlags, ValidateCommand),
      MakeCommand("list", "List in-tree skills, embodiments or suites", AddListFlags, ListCommand),
      MakeCommand("schema", "Print a JSON Schema (draft 2020-12)", AddSchemaFlags, SchemaCommand),
      MakeCommand("check",
                  "Check a skill against an embodiment's scene: sensors onto cameras, actuators "
                  "onto actuator groups; every mismatch at once (exit 3 on any)",
                  AddCheckFlags, RunCheckCli),
      MakeCommand("run",
                  "Roll out episodes headless (EGL): a skill on its embodiment, or --embodiment E "
                  "alone",
                  AddRunFlags, RunCommand),
      MakeCommand("render", "Render a task's reset state from a robot camera to a PNG",
                  AddRenderFlags, RenderStillCommand),
      MakeCommand("eval",
                  "Evaluate a skill on a benchmark suite over N workers (same results for any N)",
                  AddEvalFlags, RunEvalCli),
      MakeCommand("gate",
                  "Regression gate: static checks for every skill; --dynamic re-runs recorded "
                  "suites",
                  AddGateFlags, GateCommand),
      MakeCommand("nightly",
                  "Run every runnable skill's suites, gate them, and write a summary page",
                  AddNightlyFlags, NightlyCommand),
      MakeCommand("merge",
                  "Merge shard results (rsim eval --shard K/N) into the single run's result",
                  AddMergeFlags, MergeCommand),
      MakeCommand("submit",
                  "Shard a suite over a scheduler: a Slurm job array and its merge job (sbatch), "
                  "or a Kubernetes Indexed Job (printed)",
                  AddSubmitFlags, SubmitCommand),
      MakeCommand("replay",
                  "Feed a recorded observation sequence through a skill's policy and its chunk "
                  "schedule: the actions an episode would apply (no physics)",
                  AddReplayFlags, ReplayCommand),
      MakeCommand("bench",
                  "Measure rsim's overheads against bare MuJoCo (physics, rendering, 2 workers)",
                  AddBenchFlags, BenchCommand),
      MakeCommand("collect",
                  "Record demonstrations (HDF5 episodes, docs/datasets.md) from a scripted expert",
                  AddCollectFlags, CollectCommand),
      MakeCommand("policy", "ONNX models on rsim's own executor: inspect, run, conformance",
                  AddPolicyFlags, RunPolicyCli, /*needs_workspace=*/false),
  };
  return {std::make_move_iterator(std::begin(table)), std::make_move_iterator(std::end(table))};
}

std::string JoinArguments(const std::vector<std::string>& args) {
  std::string line;
  for (const auto& a : args) line += (line.empty() ? "" : " ") + a;
  return line;
}

}  // namespace

void AddRendererOption(CLI::App& command, std::string& renderer) {
  command.add_option("--renderer", renderer, "auto | gpu (fails without one) | cpu")
      ->check(CLI::IsMember({"auto", "gpu", "cpu"}))
      ->capture_default_str();
}

void AddPolicyMappingOption(CLI::App& command, std::string& mapping) {
  std::string names;
  for (const policies::RemoteMapping& m : policies::RemoteMappings()) {
    names += (names.empty() ? "" : ", ") + m.name;
  }
  command.add_option("--policy-mapping", mapping,
                     "A served policy's observation mapping (" + names +
                         "; default: the skill's policy_extras.server.mapping, else the "
                         "embodiment's)");
}

int RunCli(const std::vector<std::string>& args, const embodiments::Registry& registry,
           std::ostream& out, std::ostream& err) {
  CLI::App app{"rsim: simulation and benchmarking harness for robot-learning policies", "rsim"};
  app.set_version_flag("--version", "rsim " + std::string(RsimVersion()) + " (git " +
                                        std::string(BuildRevision()) + ")");
  app.require_subcommand(1);
  const std::vector<std::unique_ptr<Command>> commands = AllCommands();
  std::vector<CLI::App*> subcommands;
  for (const auto& command : commands) subcommands.push_back(command->Register(app));

  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  } catch (const CLI::ParseError& e) {
    std::ostringstream usage_out, usage_err;
    const int code = app.exit(e, usage_out, usage_err);
    out << usage_out.str();
    err << usage_err.str();
    return code == 0 ? kExitOk : kExitBadInput;
  }

  std::size_t chosen = 0;
  while (chosen < commands.size() && !subcommands[chosen]->parsed()) ++chosen;
  if (chosen == commands.size()) return kExitBadInput;
  const std::string prefix = "rsim " + subcommands[chosen]->get_name() + ": ";
  try {
    nn::ApplyKernelPathFromEnvironment();  // before any model is built
  } catch (const Error& e) {
    err << prefix << e.what() << '\n';
    return kExitBadInput;
  }
  try {
    const Workspace ws = commands[chosen]->needs_workspace() ? Workspace::Discover(registry)
                                                             : Workspace{{}, &registry};
    return commands[chosen]->Run(ws, JoinArguments(args), out, err);
  } catch (const MismatchError& e) {  // the skill does not fit the scene: the report says why
    err << prefix << e.what() << '\n';
    return kExitMismatch;
  } catch (const PolicyUnavailable& e) {
    err << prefix << e.what() << '\n';
    return kExitBadInput;
  } catch (const InputError& e) {
    err << e.what() << '\n';
    return kExitBadInput;
  } catch (const sim::SceneError& e) {
    err << e.what() << '\n';
    return kExitBadInput;
  } catch (const Error& e) {
    err << "error: " << e.what() << '\n';
    return kExitRuntime;
  } catch (const std::exception& e) {
    err << "internal error: " << e.what() << '\n';
    return kExitRuntime;
  }
}

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return RunCli(args, embodiments::Builtin(), out, err);
}

}  // namespace rsim::eval
