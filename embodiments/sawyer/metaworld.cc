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

std::array<double, 3> HandPos(const mjModel& model, const mjData& data) {
  const int hand = mj_name2id(&model, mjOBJ_BODY, "hand");
  if (hand < 0) throw Error("Meta-World scene: no body 'hand'");
  return {data.xpos[3 * hand], data.xpos[3 * hand + 1], data.xpos[3 * hand + 2]};
}

ReferenceTask::ReferenceTask(const sim::TaskSpec& spec, const mjModel& model, Goal goal)
    : goal_(goal) {
  if (!spec.ledger) {
    throw Error(spec.file.string() +
                ": error: a Meta-World task needs `ledger:` (its initial "
                "states, written by scripts/peers/make_metaworld_ledger.py)");
  }
  ledger_ = LoadLedger(*spec.ledger);
  if (ledger_.entries.empty()) throw Error(ledger_.file.string() + ": the ledger has no entries");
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
  if (goal_ != Goal::kReach) object_ = need(mjOBJ_BODY, "obj");
  for (const LedgerEntry& e : ledger_.entries) {
    CheckSize("qpos", e.qpos.size(), model.nq, ledger_);
    CheckSize("qvel", e.qvel.size(), model.nv, ledger_);
    CheckSize("qacc_warmstart", e.qacc_warmstart.size(), model.nv, ledger_);
    CheckSize("ctrl", e.ctrl.size(), model.nu, ledger_);
    if (!e.body_pos.empty() || !e.body_quat.empty()) {
      throw Error(ledger_.file.string() + ": entry " + std::to_string(e.episode) + " moves body '" +
                  (e.body_pos.empty() ? e.body_quat.begin()->first : e.body_pos.begin()->first) +
                  "' at reset; per-episode model writes need a model per worker, which rsim does "
                  "not have yet");
    }
    for (const auto& [site, pos] : e.site_pos) {
      if (site != "goal") {
        throw Error(ledger_.file.string() + ": entry " + std::to_string(e.episode) +
                    " moves site '" + site + "' at reset; only the goal marker is supported");
      }
    }
    // The welds' eq_data is the same for every reset (reset_mocap_welds): the session applies
    // it once (task.yaml model_writes); a model without it would weld the hand differently.
    for (const auto& [index, values] : e.eq_data) {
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
  if (spec.Substeps(model) != ledger_.frame_skip) {
    throw Error(spec.file.string() + ": error: control_hz gives " +
                std::to_string(spec.Substeps(model)) + " physics steps per control step; " +
                "Meta-World's frame_skip is " + std::to_string(ledger_.frame_skip));
  }
}

void ReferenceTask::Reset(const mjModel& model, mjData& data, std::uint64_t seed) const {
  const LedgerEntry& e = ledger_.ForSeed(seed);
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
  double point[3];
  if (goal_ == Goal::kReach) {  // tcp_center: the finger pads' mid-point
    for (int k = 0; k < 3; ++k) {
      point[k] = (data.site_xpos[3 * right_pad_ + k] + data.site_xpos[3 * left_pad_ + k]) / 2.0;
    }
  } else {
    for (int k = 0; k < 3; ++k) point[k] = data.xpos[3 * object_ + k];
  }
  const double d = std::sqrt((point[0] - goal[0]) * (point[0] - goal[0]) +
                             (point[1] - goal[1]) * (point[1] - goal[1]) +
                             (point[2] - goal[2]) * (point[2] - goal[2]));
  // evaluate_state's radii: reach and push 0.05 m, pick-place 0.07 m.
  return d <= (goal_ == Goal::kPickPlace ? 0.07 : 0.05) ? 1.0 : 0.0;
}

nlohmann::json ReferenceTask::ResetDraws(std::uint64_t seed) const {
  const LedgerEntry& e = ledger_.ForSeed(seed);
  return {{"ledger_entry", e.episode}, {"variation", e.variation}, {"goal", e.goal}};
}

}  // namespace rsim::embodiments::sawyer::metaworld
