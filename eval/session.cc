#include "eval/session.h"

#include <algorithm>
#include <fstream>

#include "core/confined_folder.h"
#include "core/strings.h"
#include "eval/results.h"
#include "manifest/suite.h"
#include "manifest/vocabulary.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

std::string ChooseTask(const Workspace& ws, const std::string& embodiment,
                       const std::string& requested, const manifest::Manifest* skill) {
  if (!requested.empty()) return requested;
  const embodiments::Embodiment& registered = ws.embodiments().Find(embodiment);
  if (skill != nullptr) {
    for (const auto& t : skill->evaluated_tasks) {
      for (const auto& task : registered.tasks) {
        if (task.name == t) return t;
      }
    }
  }
  if (!registered.tasks.empty()) return std::string(registered.tasks.front().name);
  ThrowInputError("--task", "embodiment '" + embodiment + "' has no task yet",
                  "an embodiment with a task");
}

// The first of the skill's embodiment tags that rsim has registered, else "".
std::string FirstRegisteredEmbodiment(const Workspace& ws, const manifest::Manifest& skill) {
  const auto& names = ws.embodiments().names();
  for (const auto& tag : skill.embodiment_tags) {
    if (std::find(names.begin(), names.end(), tag) != names.end()) return tag;
  }
  return "";
}

std::string FormatReport(const manifest::CompatibilityReport& report) {
  std::string text = report.skill + " does not fit " + report.robot + ":";
  for (const manifest::Check* c : report.failures()) {
    text += "\n  FAIL " + c->subject + ": " + c->what + "; expected " + c->expected + "; found " +
            c->found;
  }
  return text;
}

}  // namespace

MismatchError::MismatchError(manifest::CompatibilityReport report)
    : Error(FormatReport(report)), report_(std::move(report)) {}

sim::RendererChoice ParseRendererChoice(const std::string& name) {
  if (name == "gpu") return sim::RendererChoice::kGpu;
  if (name == "cpu") return sim::RendererChoice::kCpu;
  return sim::RendererChoice::kAuto;
}

namespace {

// A model file of the skill folder, read through the folder's confinement (links followed, the
// opened file checked), with the sha256 of the bytes loaded.
nn::Model LoadSkillModel(const manifest::LoadedManifest& skill, const fs::path& file,
                         const std::string& where, std::string* sha256) {
  const ConfinedFolder folder(skill.skill_dir);
  const std::string bytes = folder.Read(fs::absolute(file), nn::kMaxModelBytes, where);
  if (sha256 != nullptr) *sha256 = Sha256Hex(bytes);
  return nn::Model::FromBytes(bytes, file.string());
}

// Every file of a reference scene's package against its sha256 list, before MuJoCo reads any
// of them: rsim runs the reference's scene as it ships, or not at all. Throws rsim::InputError
// naming the list's line, the file, both hashes and the command that unpacks the package.
void VerifyReferenceScene(const sim::ReferenceScene& reference) {
  std::ifstream list(reference.hashes);
  std::vector<Diagnostic> errors;
  std::string line;
  int number = 0;
  const std::string refetch = "run " + reference.fetch;
  while (std::getline(list, line)) {
    ++number;
    if (line.empty()) continue;
    const std::size_t gap = line.find("  ");
    Diagnostic d;
    d.file = reference.hashes.string();
    d.line = number;
    d.column = 1;
    if (gap != 64) {
      d.what = "not a sha256sum line";
      d.expected = "64 hex digits, two spaces, a path under " + reference.root.string();
      d.got = line;
      errors.push_back(d);
      continue;
    }
    const std::string expected = line.substr(0, gap);
    const fs::path relative(line.substr(gap + 2));
    const fs::path file = reference.root / relative;
    if (relative.is_absolute() ||
        std::find(relative.begin(), relative.end(), "..") != relative.end()) {
      d.what = "a listed path leaves the package's folder";
      d.expected = "a relative path under " + reference.root.string();
      d.got = relative.string();
      errors.push_back(d);
      continue;
    }
    if (!fs::is_regular_file(file)) {
      d.what = reference.package + " " + reference.version + " file missing: " + file.string();
      d.expected = "the file its package ships";
      d.hint = refetch;
      errors.push_back(d);
      continue;
    }
    if (const std::string found = Sha256File(file); found != expected) {
      d.what = file.string() + " differs from " + reference.package + " " + reference.version +
               "'s (a reference scene is loaded unmodified)";
      d.expected = "sha256 " + expected;
      d.got = found;
      d.hint = refetch;
      errors.push_back(d);
    }
  }
  if (number == 0) {
    errors.push_back({.file = reference.hashes.string(),
                      .what = "empty or unreadable hash list",
                      .expected = "one sha256sum line per file of the package"});
  }
  if (!errors.empty()) throw InputError(errors);
}

// A diffusion skill's observation encoder: policy_extras.observation_encoder, a file inside the
// skill folder (the same confinement as local:// weights).
nn::Model LoadEncoder(const manifest::LoadedManifest& skill) {
  const auto& extras = skill.manifest.policy_extras;
  const std::string where = skill.file.string() + ": policy_extras.observation_encoder";
  const std::string expected = "a relative path to an .onnx file inside the skill folder";
  if (!extras.contains("observation_encoder") || !extras["observation_encoder"].is_string()) {
    ThrowInputError(
        where, "a diffusion policy needs its observation encoder", expected, {},
        extras.contains("observation_encoder") ? extras["observation_encoder"].dump() : "nothing");
  }
  const fs::path relative = extras["observation_encoder"].get<std::string>();
  const fs::path lexical = relative.lexically_normal();
  if (relative.is_absolute() || relative.extension() != ".onnx" ||
      (!lexical.empty() && *lexical.begin() == "..")) {
    ThrowInputError(where, "not a model inside the skill folder", expected, {},
                    "'" + relative.string() + "'");
  }
  return LoadSkillModel(skill, skill.skill_dir / relative, where, nullptr);
}

// Is the policy served (--policy ws://..., or the manifest's server when no --policy) on a
// mapping that sends frames as rendered?
bool ServesFramesAsRendered(const SessionOptions& options, const manifest::Manifest& m) {
  const bool served = options.policy.starts_with("ws://") ||
                      (options.policy.empty() && m.policy_server.has_value());
  std::string mapping = options.policy_mapping;
  if (mapping.empty() && m.policy_server && m.policy_server->mapping) {
    mapping = *m.policy_server->mapping;
  }
  const policies::RemoteMapping* found = policies::FindRemoteMapping(mapping);
  return served && found != nullptr && found->as_rendered;
}

}  // namespace

std::unique_ptr<Session> Session::Open(const Workspace& ws, const SessionOptions& options) {
  std::unique_ptr<Session> s(new Session());
  s->renderer_ = options.renderer;
  s->LoadSkillAndTask(ws, options);
  const manifest::Manifest* m = s->skill_ ? &s->skill_->manifest : nullptr;
  // The scene, checked against the skill before any control is applied.
  if (s->spec_.reference_scene) VerifyReferenceScene(*s->spec_.reference_scene);
  s->model_ = sim::LoadTaskModel(s->spec_, s->embodiment_dir_);
  // A skill whose own policy is an ONNX export: the model is loaded first because its image
  // inputs decide the render size (unless --width/--height say otherwise).
  const bool onnx_policy = m != nullptr && m->runtime == "onnx" &&
                           (options.policy.empty() || options.policy.starts_with("onnx"));
  RenderSize size{options.width, options.height};
  if (onnx_policy) {
    s->LoadOnnxModels(&size);
  } else if (m != nullptr && m->runtime == "onnx" && ServesFramesAsRendered(options, *m)) {
    // The skill's export, served on a mapping that sends frames as rendered: render them at the
    // export's size, so its server sees what the in-process policy would. Only the size is kept.
    s->LoadOnnxModels(&size);
    s->onnx_model_.reset();
    s->onnx_encoder_.reset();
    s->weights_sha256_.clear();
  }
  if (!size.width) size.width = options.default_width;
  if (!size.height) size.height = options.default_height;
  s->CheckAgainstScene(size);
  s->ChoosePolicy(ws, options, onnx_policy);
  s->ChooseCameras(size, options);
  s->ConfigureRollout(options);
  return s;
}

void Session::LoadSkillAndTask(const Workspace& ws, const SessionOptions& options) {
  std::string embodiment = options.embodiment;
  if (!options.skill.empty()) {
    skill_ = manifest::LoadManifest(ws.ResolveSkill(options.skill), ws.ManifestContext());
    if (embodiment.empty()) embodiment = FirstRegisteredEmbodiment(ws, skill_->manifest);
  }
  if (embodiment.empty()) {
    ThrowInputError("--embodiment", "no embodiment to run on",
                    "--skill S with an rsim embodiment, or --embodiment E (one of " +
                        JoinChoices(ws.embodiments().names()) + ")");
  }
  embodiment_ = embodiment;
  const std::string task_name =
      ChooseTask(ws, embodiment, options.task, skill_ ? &skill_->manifest : nullptr);
  task_ = &ws.embodiments().FindTask(embodiment, task_name);
  embodiment_dir_ = ws.EmbodimentDir(embodiment);
  spec_ = sim::LoadTaskSpec(embodiment_dir_ / task_name / "task.yaml");
  robot_ = manifest::LoadRobot(spec_.robot_file);
}

void Session::LoadOnnxModels(RenderSize* size) {
  const manifest::Manifest& m = skill_->manifest;
  if (skill_->local_weights.empty() || skill_->local_weights.extension() != ".onnx") {
    ThrowInputError(skill_->file.string() + ": weights_uri",
                    "runtime onnx needs the model inside the skill folder",
                    "weights_uri: local://MODEL.onnx", {}, m.weights_uri.value_or("none"));
  }
  onnx_model_ = std::make_shared<const nn::Model>(LoadSkillModel(
      *skill_, skill_->local_weights, skill_->file.string() + ": weights_uri", &weights_sha256_));
  const std::string state_key =
      robot_.robot.state ? robot_.robot.state->vla_feature_key : "observation.state";
  onnx_contract_ = policies::ContractFor(m, state_key, 0);
  if (m.model_family == "diffusion")
    onnx_encoder_ = std::make_shared<const nn::Model>(LoadEncoder(*skill_));
  const policies::ImageSize image =
      policies::OnnxImageSize(onnx_encoder_ ? *onnx_encoder_ : *onnx_model_, onnx_contract_);
  if (image.width > 0 && !size->width) size->width = image.width;
  if (image.height > 0 && !size->height) size->height = image.height;
}

void Session::CheckAgainstScene(const RenderSize& size) {
  const manifest::SceneSurface surface = sim::ExtractSurface(*model_, spec_.scene_xml.string());
  if (skill_) {
    report_ = manifest::CheckCompatibility(skill_->manifest, robot_.robot, surface,
                                           {size.width, size.height});
    if (!report_->ok()) throw MismatchError(*report_);
    actions_ = sim::ActionMap::Build(*model_, robot_.robot, report_->actuators);
  } else {
    manifest::CompatibilityReport verify;
    verify.skill = "(no skill)";
    verify.robot = robot_.robot.name;
    verify.checks = manifest::VerifyRobotAgainstScene(robot_.robot, surface);
    if (!verify.ok()) throw MismatchError(verify);
    actions_ = sim::ActionMap::BuildAll(*model_, robot_.robot);
  }
}

// The policy: a registered one, or the skill's own. rsim runs a skill's own policy when the
// manifest names a registered one (policy_extras.rsim_policy: rsim's scripted skills);
// learned policies need the in-process ONNX runtime.
void Session::ChoosePolicy(const Workspace& ws, const SessionOptions& options, bool onnx_policy) {
  std::string policy_name = options.policy;
  if (policy_name.empty() && skill_ && skill_->manifest.policy_server) {
    // The skill's own policy is served: policy_extras.server {url, mapping}, checked at load.
    own_policy_ = true;
    ChooseRemote(skill_->manifest.policy_server->url, options);
    policy_ = &ws.embodiments().FindPolicy("remote", embodiment_, task_->name);
    return;
  }
  if (policy_name.starts_with("ws://") || policy_name.starts_with("wss://")) {
    ChooseRemote(policy_name, options);
    policy_ = &ws.embodiments().FindPolicy("remote", embodiment_, task_->name);
    return;
  }
  if (policy_name == "remote") {
    ThrowInputError("--policy", "the remote policy needs its server's address",
                    "--policy ws://HOST:PORT (openpi's WebSocket protocol)", {}, policy_name);
  }
  if (policy_name.empty()) {
    if (!skill_)
      ThrowInputError("--policy", "a run without a skill needs a policy", "--policy NAME");
    const manifest::Manifest& m = skill_->manifest;
    own_policy_ = true;
    weights_ = skill_->local_weights;
    if (onnx_policy) {
      policy_name = onnx_encoder_ ? "onnx_diffusion" : "onnx";
    } else if (m.policy_extras.contains("rsim_policy") &&
               m.policy_extras["rsim_policy"].is_string()) {
      policy_name = m.policy_extras["rsim_policy"].get<std::string>();
      std::error_code ec;
      if (!weights_.empty() && fs::is_regular_file(weights_, ec)) {
        weights_sha256_ = Sha256Hex(ConfinedFolder(skill_->skill_dir)
                                        .Read(fs::absolute(weights_), nn::kMaxModelBytes,
                                              skill_->file.string() + ": weights_uri"));
      }
    } else {
      throw PolicyUnavailable(
          "cannot run " + m.name + "'s own policy: its weights (" + m.weights_uri.value_or("none") +
          ", runtime " + m.runtime +
          ") are not something rsim runs in-process (rsim runs its registered policies and "
          "ONNX exports: runtime onnx, weights_uri local://MODEL.onnx; see docs/onnx.md).\n"
          "  Run a registered policy instead, e.g. --policy scripted (or hold, random, zero).");
    }
  }
  policy_ = &ws.embodiments().FindPolicy(policy_name, embodiment_, task_->name);
  if (!onnx_model_) return;
  // Checked here, before any worker starts, so a mismatch is reported once, as a mismatch.
  onnx_contract_.n_dof = static_cast<int>(actions_.dim());
  const auto problems =
      onnx_encoder_ ? policies::CheckDiffusionContract(*onnx_encoder_, *onnx_model_, onnx_contract_)
                    : policies::CheckOnnxContract(*onnx_model_, onnx_contract_);
  if (!problems.empty()) {
    std::string what =
        "the model does not follow rsim's ONNX I/O contract for " + skill_->manifest.name + ":";
    for (const auto& p : problems) what += "\n  - " + p;
    throw PolicyUnavailable(onnx_model_->origin() + ": " + what +
                            "\n  (docs/onnx.md: inputs named by the manifest's feature keys)");
  }
}

// A served policy: the URL, the mapping (--policy-mapping, the manifest's policy_extras.server
// .mapping, else the embodiment's), the task's description as the prompt; then one probe
// connection, so an unreachable server is one clear error before any episode.
void Session::ChooseRemote(const std::string& url, const SessionOptions& options) {
  policies::RemoteEndpoint endpoint;
  endpoint.url = net::ParseWebSocketUrl(url);
  std::string mapping = options.policy_mapping;
  std::string where = "--policy-mapping";
  if (mapping.empty() && skill_ && skill_->manifest.policy_server &&
      skill_->manifest.policy_server->mapping) {
    mapping = *skill_->manifest.policy_server->mapping;
    where = skill_->file.string() + ": policy_extras.server.mapping";
  }
  if (mapping.empty()) {
    for (const policies::RemoteMapping& m : policies::RemoteMappings()) {
      if (m.embodiment == embodiment_) mapping = m.name;
    }
    where = "--policy-mapping (no default mapping for " + embodiment_ + ")";
  }
  endpoint.mapping = policies::FindRemoteMapping(mapping);
  if (endpoint.mapping == nullptr) {
    std::vector<std::string> names;
    for (const policies::RemoteMapping& m : policies::RemoteMappings()) names.push_back(m.name);
    ThrowUnknownChoice(where, "no such observation mapping", mapping, names);
  }
  endpoint.prompt = spec_.description;
  remote_ = endpoint;
  remote_metadata_ = policies::ProbeServer(*remote_);
}

// Cameras: the skill's required ones, rendered at the run's size (at least the manifest's).
void Session::ChooseCameras(const RenderSize& size, const SessionOptions& options) {
  int width = size.width.value_or(0), height = size.height.value_or(0);
  if (report_) {
    for (const auto& binding : report_->sensors) {
      const manifest::CameraDescription* cam = robot_.robot.FindCamera(binding.camera);
      cameras_.push_back({mj_name2id(model_.get(), mjOBJ_CAMERA, cam->mjcf_name().c_str()),
                          binding.vla_feature_key});
      width = std::max<int>(width, static_cast<int>(binding.width));
      height = std::max<int>(height, static_cast<int>(binding.height));
    }
  }
  if (remote_) {  // the cameras the served policy's mapping reads
    for (const policies::RemoteImage& image : remote_->mapping->images) {
      const auto cam = std::find_if(
          robot_.robot.cameras.begin(), robot_.robot.cameras.end(),
          [&](const manifest::CameraDescription& c) { return c.vla_feature_key == image.feature; });
      if (cam == robot_.robot.cameras.end()) {
        std::vector<std::string> keys;
        for (const auto& c : robot_.robot.cameras) keys.push_back(c.vla_feature_key);
        ThrowUnknownChoice("mapping " + remote_->mapping->name,
                           "robot " + robot_.robot.name + " has no camera for '" + image.key + "'",
                           image.feature, keys);
      }
      const bool have = std::any_of(cameras_.begin(), cameras_.end(), [&](const Camera& c) {
        return c.feature_key == image.feature;
      });
      if (!have) {
        cameras_.push_back(
            {mj_name2id(model_.get(), mjOBJ_CAMERA, cam->mjcf_name().c_str()), image.feature});
      }
      width = std::max<int>(width, static_cast<int>(cam->width));
      height = std::max<int>(height, static_cast<int>(cam->height));
    }
  }
  if (width == 0 && !robot_.robot.cameras.empty()) {
    width = static_cast<int>(robot_.robot.cameras.front().width);
    height = static_cast<int>(robot_.robot.cameras.front().height);
  }
  render_ = {width, height, options.shadows, options.msaa_samples};
}

void Session::ConfigureRollout(const SessionOptions& options) {
  ChunkExecution chunks;
  LatencyLimits latency;
  if (skill_) {
    const manifest::Manifest& m = skill_->manifest;
    chunks.chunk_size = static_cast<int>(m.chunk_size);
    chunks.n_action_steps = static_cast<int>(m.n_action_steps.value_or(0));
    // ACT's temporal ensembling, under LeRobot's name for its coefficient.
    if (m.policy_extras.contains("temporal_ensemble_coeff")) {
      const auto& coeff = m.policy_extras["temporal_ensemble_coeff"];
      if (!coeff.is_number() || coeff.get<double>() < 0) {
        ThrowInputError(skill_->file.string() + ": policy_extras.temporal_ensemble_coeff",
                        "must be a number >= 0",
                        "e.g. 0.01 (ACT's value: weights exp(-0.01 i), oldest chunk first)", {},
                        coeff.dump());
      }
      chunks.temporal_ensemble_coefficient = coeff.get<double>();
    }
    latency.budget_ms = m.latency_budget.per_chunk_ms;
    latency.warmup_ms = m.latency_budget.warmup_ms;
  }
  rollout_ = {.max_steps = options.max_steps.value_or(static_cast<int>(spec_.episode_steps)),
              .substeps = spec_.Substeps(*model_),
              .chunks = chunks,
              .latency = latency};
}

std::vector<fs::path> Session::scene_files() const {
  std::vector<fs::path> files = {spec_.file, spec_.scene_xml, robot_.file, robot_.mjcf_path};
  // A reference scene's includes and meshes are covered by its package's verified hash list.
  if (spec_.reference_scene) files.push_back(spec_.reference_scene->hashes);
  // A ledger is the episodes' initial states: part of what a result was measured on.
  if (spec_.ledger) files.push_back(*spec_.ledger);
  std::erase_if(files, [](const fs::path& f) { return f.empty(); });  // a robot without mjcf
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

nlohmann::json Session::SceneFileHashes() const {
  nlohmann::json hashes = nlohmann::json::object();
  for (const fs::path& f : scene_files()) {
    // Lexically: a key names the file as the workspace lays it out, wherever links lead.
    hashes[f.lexically_relative(embodiment_dir_.parent_path()).string()] = Sha256File(f);
  }
  return hashes;
}

CameraFrames::CameraFrames(const mjModel& model, sim::RendererChoice choice,
                           const sim::RenderOptions& options, std::vector<Camera> cameras)
    : context_(sim::EglContext::Create(choice)),
      renderer_(model, options),
      cameras_(std::move(cameras)) {
  buffers_.resize(cameras_.size(), std::vector<std::uint8_t>(renderer_.frame_bytes()));
  for (std::size_t i = 0; i < cameras_.size(); ++i) {
    views_.push_back({cameras_[i].feature_key, options.width, options.height, buffers_[i]});
  }
}

CameraFrames::~CameraFrames() {
  try {
    if (!context_->IsCurrent()) context_->MakeCurrent();
  } catch (const std::exception&) {
    // Nothing to free into: the context is gone with the display.
  }
}

bool CameraFrames::Render(const mjData& data, std::string* error) {
  try {
    if (!context_->IsCurrent()) context_->MakeCurrent();
    for (std::size_t i = 0; i < cameras_.size(); ++i) {
      renderer_.Render(data, cameras_[i].id, buffers_[i]);
      if (sim::AnalyzeFrame(buffers_[i]).constant) {
        *error = "the camera for " + cameras_[i].feature_key + " rendered a constant frame";
        return false;
      }
    }
  } catch (const Error& e) {
    *error = e.what();
    return false;
  }
  return true;
}

std::unique_ptr<policies::Policy> Session::CreatePolicy() const {
  return policy_->create({*model_, spec_, actions_, onnx_model_.get(), &onnx_contract_,
                          onnx_encoder_.get(), task_->expert.create, remote()});
}

Worker::Worker(const Session& session, bool need_renderer) {
  if (!session.cameras().empty() || need_renderer) {
    frames_ = std::make_unique<CameraFrames>(session.model(),
                                             ParseRendererChoice(session.renderer_choice()),
                                             session.render(), session.cameras());
  }
  task_ = session.task().create(session.spec(), session.model());
  policy_ = session.CreatePolicy();
  runner_ = std::make_unique<EpisodeRunner>(session.model(), *task_, session.actions(), *policy_,
                                            session.cameras().empty() ? nullptr : frames_.get(),
                                            session.rollout());
}

}  // namespace rsim::eval
