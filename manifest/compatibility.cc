#include "manifest/compatibility.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "manifest/field_reader.h"
#include "manifest/vocabulary.h"

namespace rsim::manifest {
namespace {

std::string Join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string text;
  for (const auto& item : items) text += (text.empty() ? "" : sep) + item;
  return text.empty() ? "none" : text;
}

std::string Size(std::int64_t w, std::int64_t h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

class Checker {
 public:
  explicit Checker(std::vector<Check>& checks) : checks_(checks) {}

  bool Add(std::string subject, std::string what, bool passed, std::string expected,
           std::string found) {
    checks_.push_back(
        {std::move(subject), std::move(what), passed, std::move(expected), std::move(found)});
    return passed;
  }

 private:
  std::vector<Check>& checks_;
};

std::string GroupSummary(const ActionGroup& g) {
  return g.control_mode + " (group " + std::to_string(g.group) + ", " + std::to_string(g.n_dof) +
         " dof, key " + g.vla_action_key + ")";
}

}  // namespace

std::vector<std::string> ModesServedBy(const SceneActuator& a) {
  if (a.transmission == "site" || a.transmission == "body") {
    return {"cartesian_pose", "cartesian_delta", "cartesian_twist"};
  }
  if (a.servo == "position") return {"joint_position", "gripper_position"};
  if (a.servo == "velocity") return {"joint_velocity"};
  if (a.servo == "motor") return {"joint_torque"};
  return {};
}

bool CompatibilityReport::ok() const {
  return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.passed; });
}

std::vector<const Check*> CompatibilityReport::failures() const {
  std::vector<const Check*> out;
  for (const auto& c : checks) {
    if (!c.passed) out.push_back(&c);
  }
  return out;
}

std::string CompatibilityReport::Format() const {
  std::ostringstream out;
  for (const Check& c : checks) {
    out << (c.passed ? "PASS " : "FAIL ") << c.subject << ": " << c.what;
    if (!c.passed || !c.found.empty()) out << "; expected " << c.expected << "; found " << c.found;
    out << '\n';
  }
  const std::size_t failed = failures().size();
  out << (failed == 0 ? "compatible" : "NOT compatible") << ": " << skill << " on " << robot << " ("
      << checks.size() - failed << " of " << checks.size() << " checks passed";
  if (failed == 0) out << ", action dim " << action_dim;
  out << ")\n";
  return out.str();
}

nlohmann::json CompatibilityReport::ToJson() const {
  nlohmann::json j = {
      {"skill", skill}, {"robot", robot}, {"compatible", ok()}, {"action_dim", action_dim}};
  j["checks"] = nlohmann::json::array();
  for (const Check& c : checks) {
    j["checks"].push_back({{"subject", c.subject},
                           {"what", c.what},
                           {"passed", c.passed},
                           {"expected", c.expected},
                           {"found", c.found}});
  }
  j["actuator_bindings"] = nlohmann::json::array();
  for (const auto& b : actuators) {
    j["actuator_bindings"].push_back({{"requirement", b.requirement},
                                      {"group", b.group},
                                      {"n_dof", b.n_dof},
                                      {"vla_action_key", b.vla_action_key},
                                      {"offset", b.offset},
                                      {"controller", b.controller}});
  }
  j["sensor_bindings"] = nlohmann::json::array();
  for (const auto& b : sensors) {
    j["sensor_bindings"].push_back({{"requirement", b.requirement},
                                    {"camera", b.camera},
                                    {"vla_feature_key", b.vla_feature_key},
                                    {"width", b.width},
                                    {"height", b.height}});
  }
  return j;
}

ResolvedActuator ResolveActuator(const ActuatorRef& ref, const SceneSurface& scene) {
  const int count = static_cast<int>(scene.actuators.size());
  if (ref.index) {
    if (*ref.index < count) return {static_cast<int>(*ref.index), ""};
    return {-1, "index " + std::to_string(*ref.index) + " is past the scene's " +
                    std::to_string(count) + " actuators (0 ... " + std::to_string(count - 1) + ")"};
  }
  std::vector<int> found;
  for (int i = 0; i < count; ++i) {
    const SceneActuator& a = scene.actuators[static_cast<std::size_t>(i)];
    const bool match = ref.joint ? a.transmission == "joint" && a.target == *ref.joint
                                 : !ref.name.empty() && a.name == ref.name;
    if (match) found.push_back(i);
  }
  if (found.size() == 1) return {found.front(), ""};
  if (found.empty()) {
    return {-1, ref.joint ? "no actuator drives joint '" + *ref.joint + "' in " + scene.source
                          : "no actuator named '" + ref.name + "' in " + scene.source};
  }
  std::string which;
  for (const int i : found) which += (which.empty() ? "" : ", ") + DescribeSceneActuator(scene, i);
  return {-1,
          "ambiguous: " + std::to_string(found.size()) + " actuators " +
              (ref.joint ? "drive joint '" + *ref.joint + "'" : "are named '" + ref.name + "'") +
              " (" + which + "); bind one by index, e.g. {index: " + std::to_string(found.front()) +
              "}"};
}

std::string DescribeSceneActuator(const SceneSurface& scene, int index) {
  const SceneActuator& a = scene.actuators[static_cast<std::size_t>(index)];
  if (!a.name.empty()) return a.name;
  return "#" + std::to_string(index) + " (unnamed, drives " + a.target + ")";
}

std::vector<Check> VerifyRobotAgainstScene(const RobotDescription& robot,
                                           const SceneSurface& scene) {
  std::vector<Check> checks;
  Checker c(checks);
  const std::string subject = "robot file";
  for (const auto& joint : robot.joints) {
    const bool found = std::find(scene.joints.begin(), scene.joints.end(), joint.mjcf_name()) !=
                       scene.joints.end();
    c.Add(subject, "joint " + joint.name + " exists in the scene", found,
          "MJCF joint '" + joint.mjcf_name() + "'",
          found ? "" : "no such joint in " + scene.source);
  }
  for (const auto& camera : robot.cameras) {
    const bool found =
        std::any_of(scene.cameras.begin(), scene.cameras.end(),
                    [&](const SceneCamera& s) { return s.name == camera.mjcf_name(); });
    std::vector<std::string> names;
    for (const auto& s : scene.cameras) names.push_back(s.name);
    c.Add(subject, "camera " + camera.name + " exists in the scene", found,
          "MJCF camera '" + camera.mjcf_name() + "'", found ? "" : "scene cameras: " + Join(names));
  }
  const bool groups_from_mjcf = robot.actuator_groups == "mjcf";
  std::set<int> declared;
  // One actuator of a dof: its own, or its mirror (which drives the other finger's joint).
  auto check_actuator = [&](const ActionGroup& group, const ActionDof& dof, const ActuatorRef& ref,
                            bool mirror) {
    const std::string what = ref.Describe() +
                             (mirror ? " mirrors " + dof.joint + " in" : " serves") + " group " +
                             std::to_string(group.group) + " (" + group.control_mode + ")";
    const ResolvedActuator resolved = ResolveActuator(ref, scene);
    if (resolved.index < 0) {
      c.Add(subject, what, false, "an MJCF actuator: " + ref.Describe(), resolved.problem);
      return;
    }
    declared.insert(resolved.index);
    const SceneActuator& a = scene.actuators[static_cast<std::size_t>(resolved.index)];
    const auto modes = ModesServedBy(a);
    const bool type_ok = std::find(modes.begin(), modes.end(), group.control_mode) != modes.end();
    const bool group_ok = !groups_from_mjcf || a.group == group.group;
    const JointDescription* joint = robot.FindJoint(dof.joint);
    // A mirror drives its own joint (the other finger); the dof's joint is the leader's.
    const bool target_ok =
        mirror || joint == nullptr || a.transmission != "joint" || a.target == joint->mjcf_name();
    // Which actuator a joint or an index chose, so the report shows it.
    std::string found = ref.name.empty() ? DescribeSceneActuator(scene, resolved.index) + "; " : "";
    if (!group_ok) found += "MJCF group " + std::to_string(a.group) + "; ";
    if (!type_ok)
      found += a.servo + " actuator on a " + a.transmission + " (serves " + Join(modes) + "); ";
    if (!target_ok) found += "drives joint " + a.target + "; ";
    c.Add(subject, what, group_ok && type_ok && target_ok,
          (groups_from_mjcf ? "MJCF group " + std::to_string(group.group) + ", " : "") +
              "an actuator serving " + group.control_mode +
              (joint && !mirror ? ", driving " + joint->mjcf_name() : ""),
          found);
  };
  auto exists = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  for (const auto& group : robot.action_groups) {
    for (const auto& dof : group.dofs) {
      check_actuator(group, dof, dof.actuator, false);
      if (dof.mirrored_by) check_actuator(group, dof, *dof.mirrored_by, true);
    }
    if (!group.controller) continue;
    const CartesianController& ctl = *group.controller;
    const std::string what =
        "group " + std::to_string(group.group) + " (" + group.control_mode + ") controller ";
    const bool site_found = exists(scene.sites, ctl.site);
    c.Add(subject, what + "site " + ctl.site + " exists in the scene", site_found,
          "MJCF site '" + ctl.site + "'", site_found ? "" : "no such site in " + scene.source);
    if (ctl.mocap_body) {
      const bool found = exists(scene.bodies, *ctl.mocap_body);
      c.Add(subject, what + "mocap body " + *ctl.mocap_body + " exists in the scene", found,
            "MJCF body '" + *ctl.mocap_body + "'", found ? "" : "no such body in " + scene.source);
    }
    if (ctl.frame_body) {
      const bool found = exists(scene.bodies, *ctl.frame_body);
      c.Add(subject, what + "base body " + *ctl.frame_body + " exists in the scene", found,
            "MJCF body '" + *ctl.frame_body + "'", found ? "" : "no such body in " + scene.source);
    }
  }
  for (int i = 0; i < static_cast<int>(scene.actuators.size()); ++i) {
    if (declared.count(i) == 0) {
      c.Add(subject,
            "scene actuator " + DescribeSceneActuator(scene, i) + " belongs to a declared group",
            false, "every MJCF actuator listed in an action group",
            "undeclared (MJCF group " +
                std::to_string(scene.actuators[static_cast<std::size_t>(i)].group) + ")");
    }
  }
  return checks;
}

CompatibilityReport CheckCompatibility(const Manifest& m, const RobotDescription& robot,
                                       const SceneSurface& scene, const RenderRequest& render) {
  CompatibilityReport report;
  report.skill = m.name;
  report.robot = robot.name;
  report.checks = VerifyRobotAgainstScene(robot, scene);
  Checker c(report.checks);

  // Embodiment tags.
  const bool any = std::count(m.embodiment_tags.begin(), m.embodiment_tags.end(), "any") > 0;
  std::vector<std::string> shared;
  for (const auto& tag : m.embodiment_tags) {
    if (std::count(robot.embodiment_tags.begin(), robot.embodiment_tags.end(), tag)) {
      shared.push_back(tag);
    }
  }
  c.Add("embodiment", "the skill's embodiment tags include the robot's", any || !shared.empty(),
        "one of [" + Join(robot.embodiment_tags) + "] (or any)",
        "[" + Join(m.embodiment_tags) + "]");

  // Sensors: the manifest's, plus a custom rig's declared surface when the robot is custom.
  std::vector<SensorRequirement> sensors = m.sensors_required;
  const bool custom_robot =
      std::count(robot.embodiment_tags.begin(), robot.embodiment_tags.end(), "custom") > 0;
  if (custom_robot && m.embodiment_extra) {
    for (const auto& s : m.embodiment_extra->sensors) sensors.push_back(s);
  }
  std::vector<std::string> keys;
  for (const auto& cam : robot.cameras) keys.push_back(cam.vla_feature_key);
  auto render_size = [&](const CameraDescription& cam) {
    return std::pair<std::int64_t, std::int64_t>{render.width.value_or(cam.width),
                                                 render.height.value_or(cam.height)};
  };
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const SensorRequirement& s = sensors[i];
    const std::string subject =
        "sensor " +
        (s.vla_feature_key ? *s.vla_feature_key : s.modality + " x" + std::to_string(s.count));
    const std::string min = Size(s.min_width.value_or(0), s.min_height.value_or(0));
    if (s.vla_feature_key) {
      const auto it =
          std::find_if(robot.cameras.begin(), robot.cameras.end(),
                       [&](const auto& cam) { return cam.vla_feature_key == *s.vla_feature_key; });
      if (!c.Add(subject, "a camera with this feature key", it != robot.cameras.end(),
                 "a camera keyed " + *s.vla_feature_key, "camera keys: " + Join(keys))) {
        continue;
      }
      const auto [w, h] = render_size(*it);
      c.Add(subject, "modality", it->modality == s.modality, s.modality,
            it->name + " is " + it->modality);
      const bool size_ok = w >= s.min_width.value_or(0) && h >= s.min_height.value_or(0);
      c.Add(subject, "render size meets the minimum", size_ok, "at least " + min,
            it->name + " renders at " + Size(w, h));
      const bool fits = w <= scene.offscreen_width && h <= scene.offscreen_height;
      c.Add(subject, "render size fits the scene's offscreen buffer", fits,
            "at most " + Size(scene.offscreen_width, scene.offscreen_height), Size(w, h));
      if (size_ok && fits) report.sensors.push_back({i, it->name, *s.vla_feature_key, w, h});
    } else {
      std::int64_t matching = 0;
      for (const auto& cam : robot.cameras) {
        const auto [w, h] = render_size(cam);
        if (cam.modality == s.modality && w >= s.min_width.value_or(0) &&
            h >= s.min_height.value_or(0)) {
          ++matching;
        }
      }
      c.Add(subject, "enough cameras of this modality and size", matching >= s.count,
            std::to_string(s.count) + " " + s.modality + " camera(s) of at least " + min,
            std::to_string(matching));
    }
  }

  // Actuators onto action groups.
  std::set<std::int64_t> bound;
  std::int64_t offset = 0;
  std::vector<std::string> offered, modes;
  for (const auto& g : robot.action_groups) {
    offered.push_back(GroupSummary(g));
    if (std::find(modes.begin(), modes.end(), g.control_mode) == modes.end())
      modes.push_back(g.control_mode);
  }
  std::map<std::string, std::int64_t> joint_owner;  // joint -> the bound group that moves it
  for (std::size_t i = 0; i < m.actuators_required.size(); ++i) {
    const ActuatorRequirement& a = m.actuators_required[i];
    const std::string subject = "actuators_required[" + std::to_string(i) + "] " + a.kind;
    std::vector<const ActionGroup*> candidates;
    for (const auto& g : robot.action_groups) {
      if (g.control_mode == a.kind && bound.count(g.group) == 0) candidates.push_back(&g);
    }
    if (candidates.size() > 1 && a.vla_action_key) {
      std::erase_if(candidates,
                    [&](const ActionGroup* g) { return g->vla_action_key != *a.vla_action_key; });
    }
    if (!c.Add(subject, "the robot advertises a group of this kind", !candidates.empty(),
               "a " + a.kind + " action group",
               candidates.empty()
                   ? "the robot offers modes " + Join(modes) + "; groups: " + Join(offered)
                   : "")) {
      continue;
    }
    if (!c.Add(subject, "exactly one group matches", candidates.size() == 1,
               "one group (set vla_action_key to choose)",
               std::to_string(candidates.size()) + " " + a.kind + " groups")) {
      continue;
    }
    const ActionGroup& g = *candidates.front();
    bool ok = true;
    if (a.n_dof) {
      ok &= c.Add(subject, "n_dof", *a.n_dof == g.n_dof, std::to_string(*a.n_dof),
                  std::to_string(g.n_dof) + " in group " + std::to_string(g.group));
    } else {
      c.Add(subject, "n_dof filled from the robot", true, "", std::to_string(g.n_dof));
    }
    if (a.vla_action_key) {
      ok &= c.Add(subject, "vla_action_key", *a.vla_action_key == g.vla_action_key,
                  *a.vla_action_key, g.vla_action_key);
    }
    const std::string takes = g.control_mode == "cartesian_delta" ? "delta" : "absolute";
    ok &= c.Add(subject, "control mode semantics", a.control_mode_semantics.mode == takes,
                a.control_mode_semantics.mode,
                "group " + std::to_string(g.group) + " takes " + takes +
                    (takes == "delta" ? " commands" : " targets"));
    if (g.controller) {
      const CartesianController& ctl = *g.controller;
      const std::string& frame = a.control_mode_semantics.reference_frame.value_or("");
      const bool frame_ok = frame == ctl.frame || (ctl.frame_body && frame == *ctl.frame_body);
      ok &= c.Add(subject, "reference frame", frame_ok, frame.empty() ? "none" : frame,
                  "group " + std::to_string(g.group) + " commands in frame " + ctl.frame +
                      (ctl.frame_body ? " (body " + *ctl.frame_body + ")" : ""));
      c.Add(subject, "controller", true, "", DescribeController(g, robot));
    }
    // Two groups over the same joints (a multi-mode arm's joint and cartesian groups) would
    // fight over the servos: one mode per joint.
    std::vector<std::string> shared_joints;
    std::int64_t other = -1;
    for (const std::string& joint : robot.MovedJoints(g)) {
      const auto owner = joint_owner.find(joint);
      if (owner != joint_owner.end()) {
        shared_joints.push_back(joint);
        other = owner->second;
      }
    }
    ok &=
        c.Add(subject, "drives joints no other bound group drives", shared_joints.empty(),
              "one bound group per joint",
              shared_joints.empty() ? ""
                                    : "group " + std::to_string(g.group) + " (" + g.control_mode +
                                          ") and group " + std::to_string(other) + " both drive " +
                                          Join(shared_joints) + "; bind one mode per joint");
    if (a.control_mode_semantics.joint_order) {
      ok &= c.Add(subject, "joint order", *a.control_mode_semantics.joint_order == g.joint_order(),
                  "[" + Join(*a.control_mode_semantics.joint_order) + "]",
                  "[" + Join(g.joint_order()) + "]");
    }
    if (a.control_mode_semantics.gripper_convention) {
      std::vector<std::string> conventions;
      for (const auto& d : g.dofs) {
        if (d.gripper_convention) conventions.push_back(*d.gripper_convention);
      }
      const bool same = !conventions.empty() &&
                        std::all_of(conventions.begin(), conventions.end(), [&](const auto& x) {
                          return x == *a.control_mode_semantics.gripper_convention;
                        });
      ok &= c.Add(subject, "gripper convention", same, *a.control_mode_semantics.gripper_convention,
                  conventions.empty() ? "no gripper dof in the group" : Join(conventions));
    }
    bound.insert(g.group);
    for (const std::string& joint : robot.MovedJoints(g)) joint_owner.emplace(joint, g.group);
    if (ok) {
      report.actuators.push_back(
          {i, g.group, g.n_dof, g.vla_action_key, offset, DescribeController(g, robot)});
      offset += g.n_dof;
    }
  }
  report.action_dim = offset;
  if (m.action_contract) {
    c.Add("action_contract", "dim equals the bound actuators' total n_dof",
          m.action_contract->dim == offset, std::to_string(m.action_contract->dim),
          std::to_string(offset));
  }
  return report;
}

}  // namespace rsim::manifest
