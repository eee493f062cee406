#include "sim/scene.h"

#include <fstream>
#include <regex>
#include <sstream>

#include "sim/mujoco_errors.h"

namespace rsim::sim {
namespace {

namespace fs = std::filesystem;

std::string Name(const mjModel& m, int type, int id) {
  const char* name = mj_id2name(&m, type, id);
  return name != nullptr ? name : "";
}

// Every file an MJCF file refers to (<include file=...>, asset file=...) must stay inside `root`
// (untrusted scenes must not read elsewhere). Follows includes recursively.
void CheckFileReferences(const fs::path& xml, const fs::path& root, int depth = 0) {
  if (depth > 16) throw SceneError(xml.string() + ": error: <include> nesting deeper than 16");
  std::ifstream in(xml);
  std::stringstream text;
  text << in.rdbuf();
  static const std::regex kFileAttribute(
      R"(\b(file|meshdir|texturedir|assetdir)\s*=\s*"([^"]*)\")");
  const std::string content = text.str();
  for (auto it = std::sregex_iterator(content.begin(), content.end(), kFileAttribute);
       it != std::sregex_iterator(); ++it) {
    const std::string value = (*it)[2];
    const fs::path target = (xml.parent_path() / value).lexically_normal();
    const auto [root_end, unused] =
        std::mismatch(root.begin(), root.end(), target.begin(), target.end());
    if (fs::path(value).is_absolute() || root_end != root.end()) {
      const std::size_t line =
          std::count(content.begin(), content.begin() + it->position(), '\n') + 1;
      throw SceneError(xml.string() + ":" + std::to_string(line) + ": error: " + (*it)[1].str() +
                       "=\"" + value + "\" leaves the scene folder; expected a path inside " +
                       root.string());
    }
    if ((*it)[1] == "file" && target.extension() == ".xml")
      CheckFileReferences(target, root, depth + 1);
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
  const fs::path root = confine_to.empty() ? xml.parent_path().parent_path()
                                           : fs::absolute(confine_to).lexically_normal();
  CheckFileReferences(xml, root);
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
  s.offscreen_width = m.vis.global.offwidth;
  s.offscreen_height = m.vis.global.offheight;
  return s;
}

}  // namespace rsim::sim
