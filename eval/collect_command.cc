#include "eval/collect_command.h"

#include <hdf5.h>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/cli.h"
#include "eval/command.h"
#include "eval/results.h"
#include "eval/rollout.h"
#include "eval/session.h"
#include "sim/task.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

// Wraps the demonstrating policy and keeps, per call, what it saw and what it returned. The
// runner asks every control step when chunks are one row long (the experts), so one call is one
// row of the dataset; CollectCommand checks that.
class RecordingPolicy : public policies::Policy {
 public:
  explicit RecordingPolicy(std::unique_ptr<policies::Policy> inner) : inner_(std::move(inner)) {}

  void Reset(std::uint64_t seed) override {
    states_.clear();
    actions_.clear();
    images_.clear();
    rows_ = 0;
    inner_->Reset(seed);
  }

  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override {
    inner_->Act(observation, chunk);
    state_dim_ = static_cast<int>(observation.state.size());
    action_dim_ = chunk.dim;
    states_.insert(states_.end(), observation.state.begin(), observation.state.end());
    const auto first_row = chunk.Row(0);
    actions_.insert(actions_.end(), first_row.begin(), first_row.end());
    images_.resize(observation.images.size());
    for (std::size_t c = 0; c < observation.images.size(); ++c) {
      const auto& image = observation.images[c];
      images_[c].insert(images_[c].end(), image.rgb.begin(), image.rgb.end());
    }
    ++rows_;
  }

  bool ObservesEveryStep() const override { return inner_->ObservesEveryStep(); }
  void Observe(const policies::Observation& observation) override { inner_->Observe(observation); }

  int rows() const { return rows_; }
  int state_dim() const { return state_dim_; }
  int action_dim() const { return action_dim_; }
  const std::vector<double>& states() const { return states_; }
  const std::vector<double>& actions() const { return actions_; }
  const std::vector<std::vector<std::uint8_t>>& images() const { return images_; }

 private:
  std::unique_ptr<policies::Policy> inner_;
  std::vector<double> states_, actions_;
  std::vector<std::vector<std::uint8_t>> images_;  // per camera, rows_ frames of H*W*3
  int rows_ = 0, state_dim_ = 0, action_dim_ = 0;
};

// An HDF5 handle closed by `close` when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const char* what, const fs::path& file)
      : id_(id), close_(close) {
    if (id_ < 0) throw Error("rsim collect: " + file.string() + ": HDF5 could not " + what);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { close_(id_); }
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void Check(herr_t status, const char* what, const fs::path& file) {
  if (status < 0) throw Error("rsim collect: " + file.string() + ": HDF5 could not " + what);
}

template <typename T>
void WriteAttribute(hid_t target, const char* name, hid_t type, const T& value,
                    const fs::path& file) {
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar space", file);
  const Handle attr(H5Acreate2(target, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                    "create an attribute", file);
  Check(H5Awrite(attr.get(), type, &value), "write an attribute", file);
}

void WriteStringAttribute(hid_t target, const char* name, const std::string& value,
                          const fs::path& file) {
  const Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy the string type", file);
  Check(H5Tset_size(type.get(), std::max<std::size_t>(1, value.size())), "size a string", file);
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar space", file);
  const Handle attr(H5Acreate2(target, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                    H5Aclose, "create an attribute", file);
  Check(H5Awrite(attr.get(), type.get(), value.c_str()), "write an attribute", file);
}

// A dataset of `dims`; images are chunked per frame and deflated (top views compress ~10x).
void WriteDataset(hid_t parent, const char* name, hid_t type, const std::vector<hsize_t>& dims,
                  const void* data, bool per_frame_chunks, const fs::path& file) {
  const Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                     H5Sclose, "create a data space", file);
  const Handle props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create dataset properties", file);
  if (per_frame_chunks && dims.front() > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk.front() = 1;
    Check(H5Pset_chunk(props.get(), static_cast<int>(chunk.size()), chunk.data()), "chunk", file);
    Check(H5Pset_deflate(props.get(), 1), "set deflate", file);
  }
  const Handle set(
      H5Dcreate2(parent, name, type, space.get(), H5P_DEFAULT, props.get(), H5P_DEFAULT), H5Dclose,
      "create a dataset", file);
  Check(H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write a dataset", file);
}

struct EpisodeMeta {
  std::uint64_t seed = 0;
  const EpisodeResult* result = nullptr;
  std::string task, embodiment, policy, skill;
};

// Writes one episode to `path` through a temporary file renamed when complete.
void WriteEpisode(const fs::path& path, const RecordingPolicy& rec, const Session& session,
                  const EpisodeMeta& meta) {
  const fs::path tmp = path.string() + ".tmp";
  {
    const Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                   "create the file", tmp);
    const int sim = 1, steps = meta.result->steps, success = meta.result->success ? 1 : 0;
    WriteAttribute(f.get(), "sim", H5T_NATIVE_INT, sim, tmp);
    WriteAttribute(f.get(), "seed", H5T_NATIVE_UINT64, meta.seed, tmp);
    WriteAttribute(f.get(), "success", H5T_NATIVE_INT, success, tmp);
    WriteAttribute(f.get(), "max_reward", H5T_NATIVE_DOUBLE, meta.result->max_reward, tmp);
    WriteAttribute(f.get(), "steps", H5T_NATIVE_INT, steps, tmp);
    WriteStringAttribute(f.get(), "task", meta.task, tmp);
    WriteStringAttribute(f.get(), "embodiment", meta.embodiment, tmp);
    WriteStringAttribute(f.get(), "policy", meta.policy, tmp);
    WriteStringAttribute(f.get(), "skill", meta.skill, tmp);
    WriteStringAttribute(f.get(), "outcome", std::string(OutcomeName(meta.result->outcome)), tmp);

    const auto rows = static_cast<hsize_t>(rec.rows());
    const Handle obs(H5Gcreate2(f.get(), "observations", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     H5Gclose, "create /observations", tmp);
    WriteDataset(obs.get(), "qpos", H5T_NATIVE_DOUBLE,
                 {rows, static_cast<hsize_t>(rec.state_dim())}, rec.states().data(), false, tmp);
    const Handle images(H5Gcreate2(obs.get(), "images", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                        H5Gclose, "create /observations/images", tmp);
    const auto& render = session.render();
    for (std::size_t c = 0; c < session.cameras().size(); ++c) {
      // The feature key observation.images.<camera> names the dataset, as ACT names cameras.
      const std::string& key = session.cameras()[c].feature_key;
      const std::string name = key.substr(key.rfind('.') + 1);
      WriteDataset(
          images.get(), name.c_str(), H5T_NATIVE_UINT8,
          {rows, static_cast<hsize_t>(render.height), static_cast<hsize_t>(render.width), 3},
          rec.images()[c].data(), true, tmp);
    }
    WriteDataset(f.get(), "action", H5T_NATIVE_DOUBLE,
                 {rows, static_cast<hsize_t>(rec.action_dim())}, rec.actions().data(), false, tmp);
    Check(H5Fflush(f.get(), H5F_SCOPE_GLOBAL), "flush the file", tmp);
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error("rsim collect: cannot rename " + tmp.string() + ": " + ec.message());
}

// dataset.json before its episodes: the format, provenance, what was recorded and how.
nlohmann::json DatasetHeader(const Session& session, const CollectOptions& options,
                             const std::string& gl_renderer) {
  nlohmann::json dataset;
  dataset["format"] = "rsim-act-hdf5/1";
  dataset["provenance"] = BaseProvenance(options.command_line);
  dataset["provenance"]["gl_renderer"] = gl_renderer;
  dataset["skill"] = session.skill() ? session.skill()->manifest.name : "";
  dataset["embodiment"] = session.embodiment();
  dataset["task"] = session.spec().name;
  dataset["policy"] = session.policy().name;
  dataset["control_hz"] = session.spec().control_hz;
  dataset["image_size"] = {session.render().height, session.render().width};
  dataset["render"] = {{"shadows", session.render().shadows},
                       {"msaa_samples", session.render().msaa_samples}};
  dataset["cameras"] = nlohmann::json::array();
  for (const auto& c : session.cameras()) dataset["cameras"].push_back(c.feature_key);
  dataset["episodes"] = nlohmann::json::array();

  return dataset;
}

}  // namespace

int CollectCommand(const Workspace& ws, const CollectOptions& options, std::ostream& out,
                   std::ostream& err) {
  if (options.episodes < 1) {
    err << "rsim collect: --episodes must be at least 1; got " << options.episodes << '\n';
    return kExitBadInput;
  }
  const fs::path dir = options.out;
  std::error_code ec;
  if (fs::exists(dir / "dataset.json", ec)) {
    err << "rsim collect: " << dir.string()
        << " already holds a dataset (dataset.json); choose an empty --out folder\n";
    return kExitBadInput;
  }
  SessionOptions so;
  so.skill = options.skill;
  so.task = options.task;
  so.policy = options.policy.empty() ? "scripted" : options.policy;
  so.width = options.width;
  so.height = options.height;
  so.shadows = options.shadows;
  so.msaa_samples = options.msaa_samples;
  so.renderer = options.renderer;
  so.max_steps = options.max_steps;
  const std::unique_ptr<Session> session = Session::Open(ws, so);
  if (session->cameras().empty()) {
    err << "rsim collect: skill " << options.skill
        << " observes no camera (sensors_required); a dataset needs at least one\n";
    return kExitBadInput;
  }
  fs::create_directories(dir, ec);
  if (ec) {
    err << "rsim collect: cannot create " << dir.string() << ": " << ec.message() << '\n';
    return kExitRuntime;
  }
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by Check(), not printed

  const sim::TaskSpec& spec = session->spec();
  CameraFrames frames(session->model(), ParseRendererChoice(session->renderer_choice()),
                      session->render(), session->cameras());
  auto task = session->task().create(spec, session->model());
  RecordingPolicy policy(session->CreatePolicy());
  RolloutConfig rollout = session->rollout();
  rollout.chunks = {};  // one row per call: the dataset keeps what was commanded at each step
  EpisodeRunner runner(session->model(), *task, session->actions(), policy, &frames, rollout);

  out << "rsim collect: " << options.episodes << " episode(s) of " << session->embodiment() << "/"
      << spec.name << " by policy " << session->policy().name << " from seed " << options.seed
      << ", cameras";
  for (const auto& c : session->cameras()) out << ' ' << c.feature_key;
  out << " at " << session->render().width << "x" << session->render().height << ", into "
      << dir.string() << '\n';

  nlohmann::json dataset = DatasetHeader(*session, options, frames.context().gl_renderer());
  const auto start = std::chrono::steady_clock::now();
  int kept = 0, successes = 0;
  for (int i = 0; i < options.episodes; ++i) {
    const std::uint64_t seed = options.seed + static_cast<std::uint64_t>(i);
    const EpisodeResult result = runner.Run(seed);
    if (result.success) ++successes;
    const bool keep = result.outcome == Outcome::kCompleted &&
                      (result.success || !options.only_successes) && policy.rows() > 0;
    if (policy.rows() != result.steps && result.outcome == Outcome::kCompleted) {
      err << "rsim collect: policy " << session->policy().name << " was asked " << policy.rows()
          << " times in " << result.steps << " steps; a demonstrating policy must act every step\n";
      return kExitBadInput;
    }
    const std::string file = "episode_" + std::to_string(kept) + ".hdf5";
    if (keep) {
      try {
        EpisodeMeta meta;
        meta.seed = seed;
        meta.result = &result;
        meta.task = spec.name;
        meta.embodiment = session->embodiment();
        meta.policy = session->policy().name;
        meta.skill = dataset["skill"].get<std::string>();
        WriteEpisode(dir / file, policy, *session, meta);
      } catch (const Error& e) {
        err << e.what() << '\n';
        return kExitRuntime;
      }
      dataset["episodes"].push_back({{"file", file},
                                     {"seed", seed},
                                     {"steps", result.steps},
                                     {"success", result.success},
                                     {"max_reward", result.max_reward}});
      ++kept;
    }
    out << "episode " << std::setw(3) << i + 1 << "/" << options.episodes << "  seed " << seed
        << "  " << (result.success ? "success" : "failure") << "  steps " << result.steps << "  "
        << OutcomeName(result.outcome) << (keep ? "  -> " + file : "  (not kept)")
        << std::endl;  // flushed: progress shows in a log file too
  }
  dataset["wall_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  dataset["successes"] = successes;
  try {
    WriteJsonAtomically(dir / "dataset.json", dataset);
  } catch (const Error& e) {
    err << "rsim collect: " << e.what() << '\n';
    return kExitRuntime;
  }
  out << "rsim collect: kept " << kept << " of " << options.episodes << " episode(s), " << successes
      << " successful, in " << std::fixed << std::setprecision(1) << dataset["wall_s"].get<double>()
      << " s: " << (dir / "dataset.json").string() << '\n';
  return kExitOk;
}

void AddCollectFlags(CLI::App& c, CollectOptions& o) {
  c.add_option("--skill", o.skill, "Skill whose cameras and actions the data serves")->required();
  c.add_option("--policy", o.policy, "Demonstrating policy (default: scripted)");
  c.add_option("--task", o.task, "Task (default: the skill's evaluated task)");
  c.add_option("--episodes", o.episodes, "Episodes")->capture_default_str();
  c.add_option("--seed", o.seed, "Seed of the first episode (training seeds)")
      ->capture_default_str();
  c.add_option("--width", o.width, "Render width (default: the cameras' own)");
  c.add_option("--height", o.height, "Render height (default: the cameras' own)");
  c.add_flag("--shadows", o.shadows, "Render shadows (as the suite the data is for does)");
  c.add_option("--msaa", o.msaa_samples, "Offscreen multisampling, as the suite's msaa_samples")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  c.add_option("--max-steps", o.max_steps, "Steps per episode (default: task's)");
  c.add_option("--out", o.out, "Dataset folder to create")->required();
  c.add_flag("--only-successes", o.only_successes, "Keep successful episodes only");
  AddRendererOption(c, o.renderer);
}

}  // namespace rsim::eval
