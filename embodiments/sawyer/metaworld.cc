#include "embodiments/sawyer/metaworld.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace rsim::embodiments::sawyer::metaworld {
namespace {

// The ledger's fields, read strictly: a malformed ledger names the file and the field.
class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  const nlohmann::json& At(const nlohmann::json& j, const std::string& key,
                           const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) Fail(where + key, "missing");
    return j.at(key);
  }
  std::vector<double> Numbers(const nlohmann::json& j, const std::string& key,
                              const std::string& where, std::size_t size = 0) const {
    const nlohmann::json& v = At(j, key, where);
    if (!v.is_array()) Fail(where + key, "not a list of numbers");
    std::vector<double> out;
    for (const auto& x : v) {
      if (!x.is_number()) Fail(where + key, "not a list of numbers");
      out.push_back(x.get<double>());
    }
    if (size != 0 && out.size() != size) {
      Fail(where + key, std::to_string(out.size()) + " numbers; expected " + std::to_string(size));
    }
    return out;
  }
  std::array<double, 3> Vec3(const nlohmann::json& j, const std::string& key,
                             const std::string& where) const {
    const std::vector<double> v = Numbers(j, key, where, 3);
    return {v[0], v[1], v[2]};
  }
  std::map<std::string, std::vector<double>> Named(const nlohmann::json& j, const std::string& key,
                                                   const std::string& where) const {
    std::map<std::string, std::vector<double>> out;
    const nlohmann::json& v = At(j, key, where);
    if (!v.is_object()) Fail(where + key, "not a mapping");
    for (const auto& [name, values] : v.items()) {
      out[name] = Numbers(v, name, where + key + ".");
    }
    return out;
  }
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw Error(file_.string() + ": error: " + field + ": " + what +
                " (the ledger is written by scripts/peers/make_metaworld_ledger.py)");
  }

 private:
  std::filesystem::path file_;
};

void CheckSize(const std::string& what, std::size_t have, int model_size, const Ledger& ledger) {
  if (static_cast<int>(have) != model_size) {
    throw Error(ledger.file.string() + ": error: " + what + " has " + std::to_string(have) +
                " values; the scene has " + std::to_string(model_size) + " (is it " + ledger.scene +
                "?)");
  }
}

// The task's ledger, which a Meta-World task cannot run without.
Ledger LoadLedgerOf(const sim::TaskSpec& spec) {
  if (!spec.ledger) {
    throw Error(spec.file.string() +
                ": error: a Meta-World task needs `ledger:` (its initial "
                "states, written by scripts/peers/make_metaworld_ledger.py)");
  }
  Ledger ledger = LoadLedger(*spec.ledger);
  if (ledger.entries.empty()) throw Error(ledger.file.string() + ": the ledger has no entries");
  return ledger;
}

// The welds' eq_data is the same for every reset (reset_mocap_welds): the session applies it
// once (task.yaml model_writes); a model without it would weld the hand differently.
void CheckWelds(const sim::TaskSpec& spec, const mjModel& model, const LedgerEntry& entry) {
  for (const auto& [index, values] : entry.eq_data) {
    const int eq = std::stoi(index);
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (eq >= model.neq || model.eq_data[eq * mjNEQDATA + static_cast<int>(k)] != values[k]) {
        throw Error(spec.file.string() + ": error: the model's eq_data[" + index +
                    "] is not what Meta-World's reset writes; task.yaml model_writes must "
                    "hold the ledger's (and the model be loaded through the session)");
      }
    }
  }
}

// The ledger's fields; nlohmann throws on a field of the wrong type.
Ledger ReadLedger(const nlohmann::json& j, const std::filesystem::path& file);

}  // namespace

const LedgerEntry* Ledger::Find(std::uint64_t seed) const {
  for (const LedgerEntry& e : entries) {
    if (e.seed == seed) return &e;
  }
  return nullptr;
}

const LedgerEntry& Ledger::ForSeed(std::uint64_t seed) const {
  if (const LedgerEntry* e = Find(seed)) return *e;
  const std::string range = entries.empty() ? "none"
                                            : std::to_string(entries.front().seed) + " ... " +
                                                  std::to_string(entries.back().seed);
  throw Error(file.string() + ": no ledger entry for seed " + std::to_string(seed) +
              "; the ledger holds seeds " + range +
              " (Meta-World's reset is its ledger: regenerate it with more episodes)");
}

Ledger LoadLedger(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot read the ledger");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw Error(file.string() + ": error: not JSON: " + e.what());
  }
  try {
    return ReadLedger(j, file);
  } catch (const nlohmann::json::exception& e) {  // a field of the wrong type
    throw Error(file.string() + ": error: " + e.what() +
                " (the ledger is written by scripts/peers/make_metaworld_ledger.py)");
  }
}

namespace {
Ledger ReadLedger(const nlohmann::json& j, const std::filesystem::path& file) {
  const Reader r(file);
  Ledger ledger;
  ledger.file = file;
  ledger.task = r.At(j, "task", "").get<std::string>();
  ledger.scene = r.At(j, "scene", "").get<std::string>();
  ledger.frame_skip = r.At(j, "frame_skip", "").get<std::int64_t>();
  ledger.max_path_length = r.At(j, "max_path_length", "").get<std::int64_t>();
  ledger.action_scale = r.At(j, "action_scale", "").get<double>();
  ledger.mocap_low = r.Vec3(j, "mocap_low", "");
  ledger.mocap_high = r.Vec3(j, "mocap_high", "");
  const nlohmann::json& entries = r.At(j, "entries", "");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const nlohmann::json& e = entries[i];
    const std::string where = "entries[" + std::to_string(i) + "].";
    LedgerEntry entry;
    entry.episode = r.At(e, "episode", where).get<std::int64_t>();
    entry.seed = r.At(e, "seed", where).get<std::uint64_t>();
    entry.variation = r.At(e, "variation", where).get<std::int64_t>();
    entry.rand_vec = r.Numbers(e, "rand_vec", where);
    entry.qpos = r.Numbers(e, "qpos", where);
    entry.qvel = r.Numbers(e, "qvel", where);
    entry.qacc_warmstart = r.Numbers(e, "qacc_warmstart", where);
    entry.ctrl = r.Numbers(e, "ctrl", where);
    entry.mocap_pos = r.Numbers(e, "mocap_pos", where, 3);
    entry.mocap_quat = r.Numbers(e, "mocap_quat", where, 4);
    entry.time = r.At(e, "time", where).get<double>();
    entry.goal = r.Vec3(e, "goal", where);
    const std::vector<double> obs = r.Numbers(e, "obs", where, kObservationSize);
    std::copy(obs.begin(), obs.end(), entry.obs.begin());
    const nlohmann::json& model = r.At(e, "model", where);
    entry.site_pos = r.Named(model, "site_pos", where + "model.");
    entry.body_pos = r.Named(model, "body_pos", where + "model.");
    entry.body_quat = r.Named(model, "body_quat", where + "model.");
    entry.eq_data = r.Named(model, "eq_data", where + "model.");
    ledger.entries.push_back(std::move(entry));
  }
  return ledger;
}
}  // namespace

namespace {

// SawyerXYZEnv._HAND_SPACE: a step's observation clips the hand position to it.
constexpr std::array<double, 3> kHandLow = {-0.525, 0.348, -0.0525};
constexpr std::array<double, 3> kHandHigh = {0.525, 1.025, 0.7};

// How an environment reports its object's quaternion (_get_quat_objects).
enum class QuatForm {
  kNone,   // zeros
  kXquat,  // data.body(...).xquat: MuJoCo's, w first
  kScipy,  // Rotation.from_matrix(xmat).as_quat() of a geom or site: SciPy's, x first
};

// One line per environment: _get_pos_objects (a body's xpos plus an offset, a geom's or a
// site's xpos) and _get_quat_objects, as metaworld/envs/sawyer_*_v3.py read them.
struct EnvObject {
  Env env;
  mjtObj position_type;
  const char* position_name;
  std::array<double, 3> offset;
  QuatForm quat;
  mjtObj quat_type;
  const char* quat_name;
};
constexpr EnvObject kEnvObjects[] = {
    {Env::kReach, mjOBJ_BODY, "obj", {0, 0, 0}, QuatForm::kScipy, mjOBJ_GEOM, "objGeom"},
    {Env::kPush, mjOBJ_BODY, "obj", {0, 0, 0}, QuatForm::kScipy, mjOBJ_GEOM, "objGeom"},
    {Env::kPickPlace, mjOBJ_BODY, "obj", {0, 0, 0}, QuatForm::kScipy, mjOBJ_GEOM, "objGeom"},
    {Env::kDoorOpen, mjOBJ_GEOM, "handle", {0, 0, 0}, QuatForm::kScipy, mjOBJ_GEOM, "handle"},
    {Env::kDrawerOpen,
     mjOBJ_BODY,
     "drawer_link",
     {0, -0.16, 0},
     QuatForm::kXquat,
     mjOBJ_BODY,
     "drawer_link"},
    {Env::kDrawerClose,
     mjOBJ_BODY,
     "drawer_link",
     {0, -0.16, 0.05},
     QuatForm::kNone,
     mjOBJ_BODY,
     ""},
    {Env::kButtonPressTopdown,
     mjOBJ_BODY,
     "button",
     {0, 0, 0.193},
     QuatForm::kXquat,
     mjOBJ_BODY,
     "button"},
    {Env::kPegInsertSide,
     mjOBJ_SITE,
     "pegGrasp",
     {0, 0, 0},
     QuatForm::kScipy,
     mjOBJ_SITE,
     "pegGrasp"},
    {Env::kWindowOpen, mjOBJ_SITE, "handleOpenStart", {0, 0, 0}, QuatForm::kNone, mjOBJ_SITE, ""},
    {Env::kWindowClose, mjOBJ_SITE, "handleCloseStart", {0, 0, 0}, QuatForm::kNone, mjOBJ_SITE, ""},
};

const EnvObject& ObjectOf(Env env) {
  for (const EnvObject& o : kEnvObjects) {
    if (o.env == env) return o;
  }
  throw Error("Meta-World: an environment without an entry in kEnvObjects");
}

int NeedId(const mjModel& model, mjtObj type, const char* name) {
  const int id = mj_name2id(&model, type, name);
  if (id < 0) {
    throw Error(std::string("Meta-World scene: no ") + mju_type2Str(type) + " '" + name +
                "' (is it the environment's own scene?)");
  }
  return id;
}

const double* Xpos(const mjData& data, mjtObj type, int id) {
  switch (type) {
    case mjOBJ_GEOM:
      return data.geom_xpos + 3 * id;
    case mjOBJ_SITE:
      return data.site_xpos + 3 * id;
    default:
      return data.xpos + 3 * id;
  }
}

const double* Xmat(const mjData& data, mjtObj type, int id) {
  return type == mjOBJ_GEOM ? data.geom_xmat + 9 * id : data.site_xmat + 9 * id;
}

double Distance(const double* a, const std::array<double, 3>& b,
                const std::array<double, 3>& weight = {1, 1, 1}) {
  double sum = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double d = (a[k] - b[k]) * weight[k];
    sum += d * d;
  }
  return std::sqrt(sum);
}

}  // namespace

std::array<double, 4> ScipyQuatFromMatrix(const double* m) {
  // SciPy's choice: the largest of the diagonal and the trace names the branch (the first on a
  // tie, as numpy's argmax), then the quaternion is normalised; its sign is not canonicalised.
  const double trace = m[0] + m[4] + m[8];
  const std::array<double, 4> decision = {m[0], m[4], m[8], trace};
  const std::size_t choice = static_cast<std::size_t>(
      std::max_element(decision.begin(), decision.end()) - decision.begin());
  auto at = [m](std::size_t r, std::size_t c) { return m[3 * r + c]; };
  std::array<double, 4> q{};
  if (choice != 3) {
    const std::size_t i = choice, j = (i + 1) % 3, k = (j + 1) % 3;
    q[i] = 1 - trace + 2 * at(i, i);
    q[j] = at(j, i) + at(i, j);
    q[k] = at(k, i) + at(i, k);
    q[3] = at(k, j) - at(j, k);
  } else {
    q[0] = at(2, 1) - at(1, 2);
    q[1] = at(0, 2) - at(2, 0);
    q[2] = at(1, 0) - at(0, 1);
    q[3] = 1 + trace;
  }
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& v : q) v /= norm;
  return q;
}

Observer::Observer(const mjModel& model, Env env)
    : env_(env),
      hand_(NeedId(model, mjOBJ_BODY, "hand")),
      right_claw_(NeedId(model, mjOBJ_BODY, "rightclaw")),
      left_claw_(NeedId(model, mjOBJ_BODY, "leftclaw")) {
  const EnvObject& o = ObjectOf(env);
  object_ = NeedId(model, o.position_type, o.position_name);
  if (o.quat != QuatForm::kNone) quat_ = NeedId(model, o.quat_type, o.quat_name);
}

Frame Observer::Current(const mjData& data) const {
  const EnvObject& o = ObjectOf(env_);
  Frame f{};
  double apart = 0;
  for (int k = 0; k < 3; ++k) {
    f[static_cast<std::size_t>(k)] = data.xpos[3 * hand_ + k];
    const double d = data.xpos[3 * right_claw_ + k] - data.xpos[3 * left_claw_ + k];
    apart += d * d;
  }
  // The claws open at most about 0.1 m apart: Meta-World normalises by it.
  f[3] = std::clamp(std::sqrt(apart) / 0.1, 0.0, 1.0);
  const std::array<double, 3> position = ObjectPosition(data);
  std::copy(position.begin(), position.end(), f.begin() + 4);
  if (o.quat == QuatForm::kXquat) {
    std::copy(data.xquat + 4 * quat_, data.xquat + 4 * quat_ + 4, f.begin() + 7);
  } else if (o.quat == QuatForm::kScipy) {
    const std::array<double, 4> q = ScipyQuatFromMatrix(Xmat(data, o.quat_type, quat_));
    std::copy(q.begin(), q.end(), f.begin() + 7);
  }
  return f;
}

std::array<double, 3> Observer::ObjectPosition(const mjData& data) const {
  const EnvObject& o = ObjectOf(env_);
  const double* p = Xpos(data, o.position_type, object_);
  return {p[0] + o.offset[0], p[1] + o.offset[1], p[2] + o.offset[2]};
}

Observation Observer::Stack(const Frame& frame, const std::array<double, 3>& goal) const {
  Observation obs{};
  std::copy(frame.begin(), frame.end(), obs.begin());
  std::copy(previous_.begin(), previous_.end(), obs.begin() + kFrameSize);
  std::copy(goal.begin(), goal.end(), obs.begin() + 2 * kFrameSize);
  return obs;
}

Observation Observer::First(const mjData& data, const std::array<double, 3>& goal) {
  previous_ = Current(data);
  return Stack(previous_, goal);
}

Observation Observer::Begin(const LedgerEntry& entry) {
  std::copy(entry.obs.begin(), entry.obs.begin() + kFrameSize, previous_.begin());
  return entry.obs;
}

Observation Observer::Next(const mjData& data, const std::array<double, 3>& goal) {
  const Frame frame = Current(data);
  Observation obs = Stack(frame, goal);
  for (std::size_t base : {std::size_t{0}, kFrameSize}) {
    for (std::size_t k = 0; k < 3; ++k)
      obs[base + k] = std::clamp(obs[base + k], kHandLow[k], kHandHigh[k]);
    obs[base + 3] = std::clamp(obs[base + 3], -1.0, 1.0);
  }
  previous_ = frame;
  return obs;
}

ReferenceTask::ReferenceTask(const sim::TaskSpec& spec, const mjModel& model, Env env)
    : env_(env), ledger_(LoadLedgerOf(spec)), observer_(model, env) {
  auto need = [&](mjtObj type, const char* name) {
    const int id = mj_name2id(&model, type, name);
    if (id < 0) {
      throw Error(spec.scene_xml.string() + ": no " + mju_type2Str(type) + " '" + name +
                  "' (is it Meta-World's " + ledger_.scene + "?)");
    }
    return id;
  };
  const int mocap_body = need(mjOBJ_BODY, "mocap");
  mocap_ = model.body_mocapid[mocap_body];
  right_pad_ = need(mjOBJ_SITE, "rightEndEffector");
  left_pad_ = need(mjOBJ_SITE, "leftEndEffector");
  if (env_ == Env::kPegInsertSide) peg_head_ = need(mjOBJ_SITE, "pegHead");
  for (const LedgerEntry& e : ledger_.entries) {
    CheckSize("qpos", e.qpos.size(), model.nq, ledger_);
    CheckSize("qvel", e.qvel.size(), model.nv, ledger_);
    CheckSize("qacc_warmstart", e.qacc_warmstart.size(), model.nv, ledger_);
    CheckSize("ctrl", e.ctrl.size(), model.nu, ledger_);
    CheckWelds(spec, model, e);
    CollectWrites(model, e);
  }
  if (spec.Substeps(model) != ledger_.frame_skip) {
    throw Error(spec.file.string() + ": error: control_hz gives " +
                std::to_string(spec.Substeps(model)) + " physics steps per control step; " +
                "Meta-World's frame_skip is " + std::to_string(ledger_.frame_skip));
  }
}
void ReferenceTask::CollectWrites(const mjModel& model, const LedgerEntry& entry) {
  const std::pair<const char*, const std::map<std::string, std::vector<double>>*> kinds[] = {
      {"body_pos", &entry.body_pos},
      {"body_quat", &entry.body_quat},
      {"site_pos", &entry.site_pos}};
  for (const auto& [kind, values] : kinds) {
    const bool site = std::string(kind) == "site_pos";
    const std::size_t size = std::string(kind) == "body_quat" ? 4 : 3;
    for (const auto& [name, value] : *values) {
      const bool known = std::any_of(writes_.begin(), writes_.end(), [&](const ModelField& f) {
        return f.kind == kind && f.name == name;
      });
      const int id = mj_name2id(&model, site ? mjOBJ_SITE : mjOBJ_BODY, name.c_str());
      if (id < 0 || value.size() != size) {
        throw Error(ledger_.file.string() + ": entry " + std::to_string(entry.episode) +
                    " writes " + kind + " of " + (site ? "site" : "body") + " '" + name + "' (" +
                    std::to_string(value.size()) + " values)" +
                    (id < 0 ? "; the scene has no such " + std::string(site ? "site" : "body")
                            : "; expected " + std::to_string(size)));
      }
      if (known) continue;
      ModelField field{kind, name, static_cast<int>(size) * id, {}};
      const double* loaded = FieldIn(model, field);
      field.loaded.assign(loaded, loaded + size);
      writes_.push_back(std::move(field));
    }
  }
}

const double* ReferenceTask::FieldIn(const mjModel& model, const ModelField& field) {
  if (field.kind == "body_quat") return model.body_quat + field.offset;
  return (field.kind == "site_pos" ? model.site_pos : model.body_pos) + field.offset;
}

double* ReferenceTask::FieldIn(mjModel& model, const ModelField& field) {
  return const_cast<double*>(FieldIn(static_cast<const mjModel&>(model), field));
}

const std::vector<double>* ReferenceTask::ValueIn(const LedgerEntry& entry,
                                                  const ModelField& field) {
  const auto& values = field.kind == "body_pos"    ? entry.body_pos
                       : field.kind == "body_quat" ? entry.body_quat
                                                   : entry.site_pos;
  const auto it = values.find(field.name);
  return it == values.end() ? nullptr : &it->second;
}

void ReferenceTask::ResetModel(mjModel& model, std::uint64_t seed) const {
  const LedgerEntry& e = ledger_.ForSeed(seed);
  for (const ModelField& field : writes_) {
    const std::vector<double>* value = ValueIn(e, field);
    const std::vector<double>& write = value ? *value : field.loaded;
    std::copy(write.begin(), write.end(), FieldIn(model, field));
  }
}

void ReferenceTask::Reset(const mjModel& model, mjData& data, std::uint64_t seed) const {
  const LedgerEntry& e = ledger_.ForSeed(seed);
  // A caller that did not write the episode's model would run another scene without a word.
  for (const ModelField& field : writes_) {
    const std::vector<double>* value = ValueIn(e, field);
    const std::vector<double>& want = value ? *value : field.loaded;
    if (!std::equal(want.begin(), want.end(), FieldIn(model, field))) {
      throw Error(ledger_.file.string() + ": the model does not hold the " + field.kind + " of '" +
                  field.name + "' that Meta-World's reset writes for seed " + std::to_string(seed) +
                  "; call ResetModel on a model of your own first");
    }
  }
  mj_resetData(&model, &data);
  std::copy(e.qpos.begin(), e.qpos.end(), data.qpos);
  std::copy(e.qvel.begin(), e.qvel.end(), data.qvel);
  std::copy(e.qacc_warmstart.begin(), e.qacc_warmstart.end(), data.qacc_warmstart);
  std::copy(e.ctrl.begin(), e.ctrl.end(), data.ctrl);
  std::copy(e.mocap_pos.begin(), e.mocap_pos.end(), data.mocap_pos + 3 * mocap_);
  std::copy(e.mocap_quat.begin(), e.mocap_quat.end(), data.mocap_quat + 4 * mocap_);
  data.time = e.time;
  mj_forward(&model, &data);
  const std::lock_guard<std::mutex> lock(goals_mutex_);
  goals_[&data] = e.goal;
}

void ReferenceTask::Step(const mjModel& model, mjData& data, int substeps) const {
  // set_xyz_action's clip of the new mocap position (the action map added the delta).
  for (int k = 0; k < 3; ++k) {
    double& p = data.mocap_pos[3 * mocap_ + k];
    p = std::clamp(p, ledger_.mocap_low[static_cast<std::size_t>(k)],
                   ledger_.mocap_high[static_cast<std::size_t>(k)]);
  }
  // gymnasium's MujocoEnv.do_simulation, then Meta-World's mj_forward.
  for (int s = 0; s < substeps; ++s) mj_step(&model, &data);
  mj_rnePostConstraint(&model, &data);
  mj_forward(&model, &data);
}

std::array<double, 3> ReferenceTask::GoalOf(const mjData& data) const {
  const std::lock_guard<std::mutex> lock(goals_mutex_);
  const auto it = goals_.find(&data);
  if (it == goals_.end()) throw Error("Meta-World task: Reward before Reset on this mjData");
  return it->second;
}

double ReferenceTask::Reward(const mjModel& /*model*/, const mjData& data) const {
  const std::array<double, 3> goal = GoalOf(data);
  // obs[4:7]; the rest of the observation (the quaternion's conversion) is not needed here.
  const std::array<double, 3> position = observer_.ObjectPosition(data);
  const double* object = position.data();
  bool success = false;
  // evaluate_state's info["success"], environment by environment.
  switch (env_) {
    case Env::kReach: {  // tcp_center: the finger pads' mid-point
      double tcp[3];
      for (int k = 0; k < 3; ++k) {
        tcp[k] = (data.site_xpos[3 * right_pad_ + k] + data.site_xpos[3 * left_pad_ + k]) / 2.0;
      }
      success = Distance(tcp, goal) <= 0.05;
      break;
    }
    case Env::kPush:
      success = Distance(object, goal) <= 0.05;
      break;
    case Env::kPickPlace:
      success = Distance(object, goal) <= 0.07;
      break;
    case Env::kDoorOpen:
      success = std::abs(object[0] - goal[0]) <= 0.08;
      break;
    case Env::kDrawerOpen:
      success = Distance(object, goal) <= 0.03;
      break;
    // TARGET_RADIUS (SawyerXYZEnv's 0.05; the class's own _TARGET_RADIUS is not read) + 0.015.
    case Env::kDrawerClose:
      success = Distance(object, goal) <= 0.05 + 0.015;
      break;
    case Env::kButtonPressTopdown:
      success = std::abs(goal[2] - object[2]) <= 0.024;
      break;
    case Env::kPegInsertSide:
      success = Distance(data.site_xpos + 3 * peg_head_, goal, {1.0, 2.0, 2.0}) <= 0.07;
      break;
    case Env::kWindowOpen:
    case Env::kWindowClose:
      success = std::abs(object[0] - goal[0]) <= 0.05;
      break;
  }
  return success ? 1.0 : 0.0;
}

nlohmann::json ReferenceTask::ResetDraws(std::uint64_t seed) const {
  const LedgerEntry& e = ledger_.ForSeed(seed);
  return {{"ledger_entry", e.episode}, {"variation", e.variation}, {"goal", e.goal}};
}

}  // namespace rsim::embodiments::sawyer::metaworld
