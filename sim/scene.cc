#include "sim/scene.h"

#include <fstream>
#include <regex>
#include <sstream>

#include "core/confined_folder.h"
#include "sim/mujoco_errors.h"

namespace rsim::sim {
namespace {

namespace fs = std::filesystem;

// MJCF files are text; the largest in-tree one is a few KiB.
constexpr std::int64_t kMaxSceneFileBytes = std::int64_t{16} << 20;

std::string Name(const mjModel& m, int type, int id) {
  const char* name = mj_id2name(&m, type, id);
  return name != nullptr ? name : "";
}

// Every file an MJCF file refers to (<include file=...>, asset file=..., a cube texture's
// fileright=... and the other faces, meshdir=...) must stay inside the scene folder `root` with
// links followed (untrusted scenes must not read elsewhere). A name is checked where MuJoCo may
// look for it: beside the including file and under each asset directory the file declares; any
// candidate that exists must resolve inside. Follows includes recursively.
void CheckFileReferences(const fs::path& xml, const ConfinedFolder& root, int depth = 0) {
  if (depth > 16) throw SceneError(xml.string() + ": error: <include> nesting deeper than 16");
  const std::string content = root.Read(xml, kMaxSceneFileBytes);
  static const std::regex kFileAttribute(
      R"(\b(file[a-z]*|meshdir|texturedir|assetdir)\s*=\s*"([^"]*)\")");
  std::vector<fs::path> bases = {xml.parent_path()};
  for (auto it = std::sregex_iterator(content.begin(), content.end(), kFileAttribute);
       it != std::sregex_iterator(); ++it) {
    if ((*it)[1].str().ends_with("dir")) bases.push_back(xml.parent_path() / (*it)[2].str());
  }
  for (auto it = std::sregex_iterator(content.begin(), content.end(), kFileAttribute);
       it != std::sregex_iterator(); ++it) {
    const std::string attribute = (*it)[1];
    const std::string value = (*it)[2];
    const std::size_t line =
        std::count(content.begin(), content.begin() + it->position(), '\n') + 1;
    const std::string where = xml.string() + ":" + std::to_string(line) + ": " + attribute;
    // First the name as written (no `..` out, nothing absolute), then the file it leads to.
    const fs::path target = (xml.parent_path() / value).lexically_normal();
    const fs::path inside = target.lexically_relative(root.given());
    if (fs::path(value).is_absolute() || inside.empty() || *inside.begin() == "..") {
      throw SceneError(xml.string() + ":" + std::to_string(line) + ": error: " + attribute + "=\"" +
                       value + "\" leaves the scene folder; expected a path inside " +
                       root.given().string());
    }
    std::error_code ec;
    if (attribute.ends_with("dir")) {
      if (fs::exists(fs::symlink_status(target, ec))) root.OpenDirectory(inside, false, where);
      continue;
    }
    for (const fs::path& base : bases) {
      const fs::path candidate = (base / value).lexically_normal();
      const bool present = fs::exists(fs::symlink_status(candidate, ec));
      if (present) root.Resolve(candidate, where);
    }
    if (attribute == "file" && target.extension() == ".xml" && fs::exists(target, ec)) {
      CheckFileReferences(target, root, depth + 1);
    }
  }
}

}  // namespace

ModelPtr LoadModel(const fs::path& xml_path, const fs::path& confine_to) {
  InstallMujocoLogHandler();
  std::error_code ec;
  if (!fs::is_regular_file(xml_path, ec)) {
    throw SceneError(xml_path.string() + ": error: no such scene file");
  }
  const fs::path xml = fs::absolute(xml_path).lexically_normal();
  const ConfinedFolder root(confine_to.empty() ? xml.parent_path().parent_path()
                                               : fs::absolute(confine_to).lexically_normal(),
                            "scene folder");  // given() is absolute: the lexical check uses it
  try {
    CheckFileReferences(xml, root);
  } catch (const InputError& e) {
    throw SceneError(e.what());
  }
  char error[1024] = "";
  mjModel* raw = nullptr;
  std::string guard_error;
  auto load = [&] { raw = mj_loadXML(xml.c_str(), nullptr, error, sizeof(error)); };
  if (!Guarded(load, &guard_error)) {
    throw SceneError(xml_path.string() + ": error: MuJoCo: " + guard_error);
  }
  if (raw == nullptr) throw SceneError(xml_path.string() + ": error: " + std::string(error));
  return ModelPtr(raw);
}

ModelPtr LoadModelFromString(const std::string& xml) {
  InstallMujocoLogHandler();
  mjSpec* spec = nullptr;
  char error[1024] = "";
  spec = mj_parseXMLString(xml.c_str(), nullptr, error, sizeof(error));
  if (spec == nullptr) throw SceneError(std::string("<string>: error: ") + error);
  mjModel* raw = nullptr;
  std::string guard_error;
  auto compile = [&] { raw = mj_compile(spec, nullptr); };
  const bool ok = Guarded(compile, &guard_error);
  std::string message = ok && raw == nullptr ? mjs_getError(spec) : guard_error;
  mj_deleteSpec(spec);
  if (!ok || raw == nullptr) throw SceneError("<string>: error: " + message);
  return ModelPtr(raw);
}

manifest::SceneSurface ExtractSurface(const mjModel& m, const std::string& source) {
  manifest::SceneSurface s;
  s.source = source;
  for (int j = 0; j < m.njnt; ++j) s.joints.push_back(Name(m, mjOBJ_JOINT, j));
  for (int i = 0; i < m.nu; ++i) {
    manifest::SceneActuator a;
    a.name = Name(m, mjOBJ_ACTUATOR, i);
    a.group = m.actuator_group[i];
    const mjtNum* gain = m.actuator_gainprm + i * mjNGAIN;
    const mjtNum* bias = m.actuator_biasprm + i * mjNBIAS;
    const bool fixed_gain = m.actuator_gaintype[i] == mjGAIN_FIXED;
    if (fixed_gain && m.actuator_biastype[i] == mjBIAS_NONE) {
      a.servo = "motor";
    } else if (fixed_gain && m.actuator_biastype[i] == mjBIAS_AFFINE && bias[1] != 0 &&
               bias[1] == -gain[0]) {
      a.servo = "position";  // force = kp * (ctrl - length) - kv * velocity
    } else if (fixed_gain && m.actuator_biastype[i] == mjBIAS_AFFINE && bias[1] == 0 &&
               bias[2] != 0 && bias[2] == -gain[0]) {
      a.servo = "velocity";  // force = kv * (ctrl - velocity)
    } else {
      a.servo = "other";
    }
    const int target = m.actuator_trnid[2 * i];
    switch (m.actuator_trntype[i]) {
      case mjTRN_JOINT:
        a.transmission = "joint";
        a.target = Name(m, mjOBJ_JOINT, target);
        break;
      case mjTRN_JOINTINPARENT:
        a.transmission = "jointinparent";
        a.target = Name(m, mjOBJ_JOINT, target);
        break;
      case mjTRN_TENDON:
        a.transmission = "tendon";
        a.target = Name(m, mjOBJ_TENDON, target);
        break;
      case mjTRN_SITE:
        a.transmission = "site";
        a.target = Name(m, mjOBJ_SITE, target);
        break;
      case mjTRN_BODY:
        a.transmission = "body";
        a.target = Name(m, mjOBJ_BODY, target);
        break;
      default:
        a.transmission = "slidercrank";
        break;
    }
    a.ctrl_limited = m.actuator_ctrllimited[i] != 0;
    a.ctrl_min = m.actuator_ctrlrange[2 * i];
    a.ctrl_max = m.actuator_ctrlrange[2 * i + 1];
    s.actuators.push_back(std::move(a));
  }
  for (int c = 0; c < m.ncam; ++c) {
    s.cameras.push_back({Name(m, mjOBJ_CAMERA, c), m.cam_fovy[c]});
  }
  for (int k = 0; k < m.nsensor; ++k) s.sensors.push_back(Name(m, mjOBJ_SENSOR, k));
  for (int k = 0; k < m.nsite; ++k) s.sites.push_back(Name(m, mjOBJ_SITE, k));
  for (int k = 0; k < m.nbody; ++k) s.bodies.push_back(Name(m, mjOBJ_BODY, k));
  for (int k = 0; k < m.nkey; ++k) s.keyframes.push_back(Name(m, mjOBJ_KEY, k));
  s.offscreen_width = m.vis.global.offwidth;
  s.offscreen_height = m.vis.global.offheight;
  return s;
}

}  // namespace rsim::sim
