#include "eval/cli.h"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <iomanip>

#include "eval/bench_command.h"
#include "eval/build_info.h"
#include "eval/check_command.h"
#include "eval/collect_command.h"
#include "eval/eval_command.h"
#include "eval/gate_command.h"
#include "eval/matrix.h"
#include "eval/nightly_command.h"
#include "eval/policy_command.h"
#include "eval/render_command.h"
#include "eval/results.h"
#include "eval/run_command.h"
#include "eval/workspace.h"
#include "manifest/error.h"
#include "manifest/manifest.h"
#include "manifest/robot_description.h"
#include "manifest/suite.h"
#include "manifest/vocabulary.h"
#include "sim/scene.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

enum class DocumentKind { kManifest, kRobot, kSuite };

// What a file is, from where it lives: robot.yaml, eval/suites/*.yaml, else a manifest.
DocumentKind GuessKind(const fs::path& file) {
  if (file.filename() == "robot.yaml" || file.filename().string().ends_with("_robot.yaml")) {
    return DocumentKind::kRobot;
  }
  if (file.parent_path().filename() == "suites") return DocumentKind::kSuite;
  return DocumentKind::kManifest;
}

struct ValidateOptions {
  std::vector<std::string> files;
  std::string as;
  bool explain = false;
};

int Validate(const Workspace& ws, const ValidateOptions& options, std::ostream& out,
             std::ostream& err) {
  std::vector<fs::path> files(options.files.begin(), options.files.end());
  if (files.empty()) {
    // Everything in-tree: skills, robots, suites.
    for (const auto& f : ws.SkillManifests()) files.push_back(f);
    for (const auto& f : ws.RobotFiles()) files.push_back(f);
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(ws.suites_dir(), ec)) {
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
    }
  }
  manifest::ManifestContext context;
  context.suite_ids = manifest::SuiteIds(ws.suites_dir());
  int failed = 0;
  for (const fs::path& file : files) {
    DocumentKind kind = GuessKind(file);
    if (options.as == "manifest") kind = DocumentKind::kManifest;
    if (options.as == "robot") kind = DocumentKind::kRobot;
    if (options.as == "suite") kind = DocumentKind::kSuite;
    try {
      switch (kind) {
        case DocumentKind::kManifest: {
          const manifest::LoadedManifest loaded = manifest::LoadManifest(file, context);
          if (options.explain) out << manifest::ExplainManifest(loaded).dump(2) << '\n';
          out << "ok  " << file.string() << "  (skill " << loaded.manifest.name << ")\n";
          break;
        }
        case DocumentKind::kRobot: {
          const manifest::LoadedRobot loaded = manifest::LoadRobot(file);
          out << "ok  " << file.string() << "  (robot " << loaded.robot.name << ")\n";
          break;
        }
        case DocumentKind::kSuite: {
          const manifest::LoadedSuite loaded = manifest::LoadSuite(file);
          out << "ok  " << file.string() << "  (suite " << loaded.suite.id << ")\n";
          break;
        }
      }
    } catch (const InputError& e) {
      ++failed;
      err << e.what() << '\n';
      out << "FAIL " << file.string() << "  (" << e.diagnostics().size() << " error"
          << (e.diagnostics().size() == 1 ? "" : "s") << ")\n";
    }
  }
  out << files.size() - failed << " of " << files.size() << " files valid\n";
  return failed == 0 ? kExitOk : kExitBadInput;
}

int List(const Workspace& ws, const std::string& what, std::ostream& out) {
  if (what == "skills") {
    manifest::ManifestContext context;
    context.suite_ids = manifest::SuiteIds(ws.suites_dir());
    for (const auto& file : ws.SkillManifests()) {
      const std::string dir = file.parent_path().filename().string();
      try {
        const auto loaded = manifest::LoadManifest(file, context);
        std::string tags;
        for (const auto& t : loaded.manifest.embodiment_tags) tags += (tags.empty() ? "" : ",") + t;
        out << std::left << std::setw(22) << dir << ' ' << std::setw(10)
            << loaded.manifest.model_family.value_or(loaded.manifest.kind) << ' ' << std::setw(16)
            << tags << ' ' << loaded.manifest.weights_uri.value_or("-") << '\n';
      } catch (const InputError& e) {
        out << std::left << std::setw(22) << dir << " INVALID (" << e.diagnostics().size()
            << " errors; rsim validate " << file.string() << ")\n";
      }
    }
  } else if (what == "embodiments") {
    for (const std::string& e : manifest::CanonicalEmbodiments()) {
      const bool has_scene = fs::is_regular_file(ws.scenes_dir() / e / "robot.yaml");
      out << std::left << std::setw(16) << e << ' '
          << (has_scene ? (ws.scenes_dir() / e).string() : std::string("(no scene yet)")) << '\n';
    }
  } else if (what == "suites") {
    for (const auto& loaded : manifest::LoadSuites(ws.suites_dir())) {
      const auto& s = loaded.suite;
      std::string tasks;
      for (const auto& t : s.tasks) tasks += (tasks.empty() ? "" : ",") + t;
      out << std::left << std::setw(30) << s.id << ' ' << std::setw(14) << s.embodiment << ' '
          << std::setw(24) << tasks << ' ' << s.episodes << " episodes from seed " << s.base_seed
          << '\n';
    }
  }
  return kExitOk;
}

int Schema(const Workspace& ws, const std::string& what, std::ostream& out) {
  if (what == "manifest") {
    out << manifest::ManifestJsonSchema(manifest::SuiteIds(ws.suites_dir())).dump(2) << '\n';
  }
  if (what == "robot") out << manifest::RobotJsonSchema().dump(2) << '\n';
  if (what == "suite") out << manifest::SuiteJsonSchema().dump(2) << '\n';
  return kExitOk;
}

}  // namespace

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"rsim: simulation and benchmarking harness for robot-learning policies", "rsim"};
  app.set_version_flag("--version", "rsim " + std::string(RsimVersion()) + " (git " +
                                        std::string(BuildRevision()) + ")");
  app.require_subcommand(1);

  ValidateOptions validate;
  CLI::App* validate_cmd = app.add_subcommand(
      "validate", "Validate rSkill manifests, robot files and suite files (default: all in-tree)");
  validate_cmd->add_option("files", validate.files, "Files to validate");
  validate_cmd->add_option("--as", validate.as, "Treat every file as this kind")
      ->check(CLI::IsMember({"manifest", "robot", "suite"}));
  validate_cmd->add_flag(
      "--explain", validate.explain,
      "Print each manifest normalised: defaults, derived fields, resolved weights");

  std::string list_what;
  CLI::App* list_cmd = app.add_subcommand("list", "List in-tree skills, embodiments or suites");
  list_cmd->add_option("what", list_what, "skills | embodiments | suites")
      ->required()
      ->check(CLI::IsMember({"skills", "embodiments", "suites"}));

  std::string schema_what;
  CLI::App* schema_cmd = app.add_subcommand("schema", "Print a JSON Schema (draft 2020-12)");
  schema_cmd->add_option("what", schema_what, "manifest | robot | suite")
      ->required()
      ->check(CLI::IsMember({"manifest", "robot", "suite"}));

  CheckOptions check;
  CLI::App* check_cmd = app.add_subcommand(
      "check",
      "Check a skill against an embodiment's scene: sensors onto cameras, actuators onto "
      "actuator groups; every mismatch at once (exit 3 on any)");
  bool check_all = false;
  std::string check_expected =
      std::string(RSIM_SOURCE_DIR) + "/tests/testdata/compatibility_matrix.yaml";
  check_cmd->add_option("--skill", check.skill, "Skill name under rskills/, folder or rskill.yaml");
  check_cmd->add_flag(
      "--all", check_all,
      "Every in-tree skill on every embodiment, against the expected matrix (exit 1 "
      "on any difference)");
  check_cmd->add_option("--expected", check_expected, "The expected matrix for --all");
  check_cmd->add_option("--embodiment", check.embodiment,
                        "Embodiment to check against (default: the skill's first with a scene)");
  check_cmd->add_option("--scene", check.scene, "A custom rig's MJCF (with --robot)");
  check_cmd->add_option("--robot", check.robot, "The robot file describing --scene");
  check_cmd->add_option("--width", check.width, "Render width (default: each camera's own)");
  check_cmd->add_option("--height", check.height, "Render height (default: each camera's own)");
  check_cmd->add_flag("--json", check.json, "Print the report as JSON");

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand(
      "run",
      "Roll out episodes headless (EGL): a skill on its embodiment, or --embodiment E alone");
  run_cmd->add_option("--skill", run.skill, "Skill name under rskills/, folder or rskill.yaml");
  run_cmd->add_option("--embodiment", run.embodiment, "Embodiment (default: the skill's)");
  run_cmd->add_option("--task", run.task, "Task (default: the skill's evaluated task)");
  run_cmd->add_option("--policy", run.policy,
                      "Registered policy instead of the skill's own: scripted, hold, random, zero");
  run_cmd->add_option("--episodes", run.episodes, "Number of episodes")->capture_default_str();
  run_cmd->add_option("--seed", run.seed, "Seed of the first episode (episode i: seed + i)");
  run_cmd->add_option("--video", run.video, "Write an H.264 mp4 of the observed camera");
  run_cmd->add_option("--json", run.json, "Write per-episode results and the summary as JSON");
  run_cmd->add_option("--renderer", run.renderer, "auto | gpu (fails without one) | cpu")
      ->check(CLI::IsMember({"auto", "gpu", "cpu"}))
      ->capture_default_str();
  run_cmd->add_option("--width", run.width, "Render width (default: the cameras' own)");
  run_cmd->add_option("--height", run.height, "Render height (default: the cameras' own)");

  RenderStillOptions still;
  CLI::App* render_cmd =
      app.add_subcommand("render", "Render a task's reset state from a robot camera to a PNG");
  render_cmd->add_option("--embodiment", still.embodiment, "Embodiment")->required();
  render_cmd->add_option("--task", still.task, "Task (default: the embodiment's first)");
  render_cmd->add_option("--camera", still.camera, "Robot camera (default: the first)");
  render_cmd->add_option("--seed", still.seed, "Episode seed of the reset")->capture_default_str();
  render_cmd->add_option("--width", still.width, "Width (default: the camera's)");
  render_cmd->add_option("--height", still.height, "Height (default: the camera's)");
  render_cmd->add_option("--out", still.out, "PNG file to write")->required();
  render_cmd->add_option("--renderer", still.renderer, "auto | gpu | cpu")
      ->check(CLI::IsMember({"auto", "gpu", "cpu"}));

  EvalOptions eval;
  CLI::App* eval_cmd = app.add_subcommand(
      "eval", "Evaluate a skill on a benchmark suite over N workers (same results for any N)");
  eval_cmd->add_option("--skill", eval.skill, "Skill name under rskills/, folder or rskill.yaml")
      ->required();
  eval_cmd->add_option("--suite", eval.suite, "Suite id (eval/suites/<id>.yaml)")->required();
  eval_cmd->add_option("--jobs", eval.jobs, "Worker threads")->capture_default_str();
  eval_cmd->add_option("--episodes", eval.episodes,
                       "Episodes per task (fewer than the suite's is a smoke run: never recorded)");
  eval_cmd->add_option("--policy", eval.policy, "A registered policy instead of the skill's own");
  eval_cmd->add_option("--out", eval.out, "Output folder (default: results/runs/...)");
  eval_cmd->add_flag("--record", eval.record,
                     "Write rskills/<skill>/eval/<suite>.json and the manifest's benchmarks entry "
                     "(full-protocol runs of the skill's own policy only)");
  eval_cmd->add_option("--shard", eval.shard,
                       "K/N: run episodes i with i mod N == K (default: from Slurm or Kubernetes "
                       "Indexed Job variables, else 0/1)");
  eval_cmd->add_option("--renderer", eval.renderer, "auto | gpu | cpu")
      ->check(CLI::IsMember({"auto", "gpu", "cpu"}));
  std::string resume_dir;
  CLI::Option* resume_opt =
      eval_cmd
          ->add_option("--resume", resume_dir,
                       "Continue the interrupted run in OUT_DIR (or in --out) from its journal; "
                       "the result equals an uninterrupted run's")
          ->expected(0, 1);

  GateOptions gate;
  CLI::App* gate_cmd = app.add_subcommand(
      "gate", "Regression gate: static checks for every skill; --dynamic re-runs recorded suites");
  gate_cmd->add_option("--skill", gate.skill, "One skill");
  gate_cmd->add_flag("--all", gate.all, "Every skill under rskills/");
  gate_cmd->add_flag("--dynamic", gate.dynamic,
                     "Re-run each recorded suite on the same seeds and test for a real drop");
  gate_cmd->add_option("--episodes", gate.episodes, "Dynamic: the first N episodes of each suite");
  gate_cmd->add_option("--policy", gate.policy,
                       "Dynamic: a candidate policy in place of the skill's own");
  gate_cmd->add_option("--jobs", gate.jobs, "Worker threads")->capture_default_str();
  gate_cmd->add_option("--junit", gate.junit, "Write JUnit XML");

  NightlyOptions nightly;
  CLI::App* nightly_cmd = app.add_subcommand(
      "nightly", "Run every runnable skill's suites, gate them, and write a summary page");
  nightly_cmd->add_option("--out", nightly.out, "Output folder, e.g. results/nightly/2026-12-12")
      ->required();
  nightly_cmd->add_option("--jobs", nightly.jobs, "Worker threads")->capture_default_str();
  nightly_cmd->add_flag(
      "--no-videos", [&](std::int64_t) { nightly.videos = false; },
      "Skip filming the first episode of each suite");

  std::string merge_out;
  std::vector<std::string> merge_inputs;
  CLI::App* merge_cmd = app.add_subcommand(
      "merge", "Merge shard results (rsim eval --shard K/N) into the single run's result");
  merge_cmd->add_option("--out", merge_out, "Merged result.json to write")->required();
  merge_cmd->add_option("shards", merge_inputs, "Shard result.json files")->required();

  BenchOptions bench;
  CLI::App* bench_cmd = app.add_subcommand(
      "bench", "Measure rsim's overheads against bare MuJoCo (physics, rendering, 2 workers)");
  bench_cmd->add_flag("--quick", bench.quick, "Fewer repeats and episodes (minutes on 2 cores)");
  bench_cmd->add_option("--json", bench.json, "Write the report as JSON");
  bench_cmd->add_option("--peer-python", bench.peer_python,
                        "Python for the peers (onnxruntime, gym-aloha); default: the first of "
                        ".venv-peers, .venv-export and python3 that imports each");

  CollectOptions collect;
  CLI::App* collect_cmd = app.add_subcommand(
      "collect", "Record demonstrations (HDF5 episodes, docs/datasets.md) from a scripted expert");
  collect_cmd
      ->add_option("--skill", collect.skill, "Skill whose cameras and actions the data serves")
      ->required();
  collect_cmd->add_option("--policy", collect.policy, "Demonstrating policy (default: scripted)");
  collect_cmd->add_option("--task", collect.task, "Task (default: the skill's evaluated task)");
  collect_cmd->add_option("--episodes", collect.episodes, "Episodes")->capture_default_str();
  collect_cmd->add_option("--seed", collect.seed, "Seed of the first episode (training seeds)")
      ->capture_default_str();
  collect_cmd->add_option("--width", collect.width, "Render width (default: the cameras' own)");
  collect_cmd->add_option("--height", collect.height, "Render height (default: the cameras' own)");
  collect_cmd->add_option("--max-steps", collect.max_steps, "Steps per episode (default: task's)");
  collect_cmd->add_option("--out", collect.out, "Dataset folder to create")->required();
  collect_cmd->add_flag("--only-successes", collect.only_successes,
                        "Keep successful episodes only");
  collect_cmd->add_option("--renderer", collect.renderer, "auto | gpu | cpu")
      ->check(CLI::IsMember({"auto", "gpu", "cpu"}));

  PolicyOptions policy;
  CLI::App* policy_cmd = AddPolicyCommand(app, policy);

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

  const Workspace ws = Workspace::Discover();
  try {
    if (validate_cmd->parsed()) return Validate(ws, validate, out, err);
    if (list_cmd->parsed()) return List(ws, list_what, out);
    if (schema_cmd->parsed()) return Schema(ws, schema_what, out);
    if (check_cmd->parsed()) {
      if (check_all) return CheckAllCommand(ws, check_expected, out);
      if (check.skill.empty()) {
        err << "rsim check: give --skill S or --all\n";
        return kExitBadInput;
      }
      return CheckCommand(ws, check, out);
    }
    if (render_cmd->parsed()) return RenderStillCommand(ws, still, out);
    if (eval_cmd->parsed()) {
      for (const auto& a : args) eval.command_line += (eval.command_line.empty() ? "" : " ") + a;
      if (resume_opt->count() > 0) {
        eval.resume = true;
        if (!resume_dir.empty()) {
          if (!eval.out.empty() && fs::path(eval.out) != fs::path(resume_dir)) {
            err << "rsim eval: --resume " << resume_dir << " and --out " << eval.out
                << " name different folders; expected one run folder\n";
            return kExitBadInput;
          }
          eval.out = resume_dir;
        }
      }
      return EvalCommand(ws, eval, out, err);
    }
    if (gate_cmd->parsed()) return GateCommand(ws, gate, out, err);
    if (policy_cmd->parsed()) return PolicyCommand(policy, out, err);
    if (collect_cmd->parsed()) {
      for (const auto& a : args)
        collect.command_line += (collect.command_line.empty() ? "" : " ") + a;
      return CollectCommand(ws, collect, out, err);
    }
    if (bench_cmd->parsed()) {
      for (const auto& a : args) bench.command_line += (bench.command_line.empty() ? "" : " ") + a;
      return BenchCommand(ws, bench, out, err);
    }
    if (nightly_cmd->parsed()) {
      for (const auto& a : args)
        nightly.command_line += (nightly.command_line.empty() ? "" : " ") + a;
      return NightlyCommand(ws, nightly, out, err);
    }
    if (merge_cmd->parsed()) {
      std::vector<nlohmann::json> shards;
      for (const auto& f : merge_inputs) shards.push_back(ReadJsonFile(f));
      const nlohmann::json merged = MergeShards(shards);
      WriteJsonAtomically(merge_out, merged);
      out << "merged " << shards.size() << " shards (" << merged["episodes"].size()
          << " episodes, score " << merged["summary"]["score"].get<double>() << ") into "
          << merge_out << '\n';
      return kExitOk;
    }
    if (run_cmd->parsed()) {
      if (run.skill.empty() && run.embodiment.empty()) {
        err << "rsim run: give --skill S or --embodiment E\n";
        return kExitBadInput;
      }
      for (const auto& a : args) run.command_line += (run.command_line.empty() ? "" : " ") + a;
      return RunCommand(ws, run, out, err);
    }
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
  return kExitBadInput;
}

}  // namespace rsim::eval
