#include "manifest/robot_description.h"

#include <algorithm>
#include <regex>
#include <set>
#include <sstream>

#include "manifest/field_reader.h"
#include "manifest/patterns.h"
#include "manifest/vocabulary.h"

namespace rsim::manifest {
namespace {

Spec<std::string> Name() {
  return String({.pattern = patterns::kIdentifier, .expected = "a name (letters, digits, _./-)"});
}

void ParseJoint(ObjectReader& r, JointDescription& j) {
  r.Required("name", j.name, Name());
  r.Optional("mjcf_joint", j.mjcf_joint, Name(), "the MJCF joint; default: name");
  r.Required("type", j.type, Enum(JointTypes()));
  r.Default("role", j.role, Enum(JointRoles()));
  r.Optional("range", j.range, ListOf(Number(), {.min_items = 2}), "[lo, hi] in rad or m");
}

void ParseCamera(ObjectReader& r, CameraDescription& c) {
  r.Required("name", c.name, Name());
  r.Optional("mjcf_camera", c.mjcf_camera, Name(), "the MJCF camera; default: name");
  r.Required("width", c.width, Integer({.minimum = 1, .maximum = 8192}));
  r.Required("height", c.height, Integer({.minimum = 1, .maximum = 8192}));
  r.Required("fps", c.fps, Number({.exclusive_minimum = 0.0}));
  r.Default("modality", c.modality, Enum(SensorModalities()));
  r.Required("vla_feature_key", c.vla_feature_key, String({.min_length = 1}));
}

struct ActuatorSelector {
  std::optional<std::string> joint;
  std::optional<std::int64_t> index;
};

void ParseActuatorSelector(ObjectReader& r, ActuatorSelector& s) {
  r.Optional("joint", s.joint, Name(), "the MJCF joint the actuator drives");
  r.Optional("index", s.index, Integer({.minimum = 0}),
             "the actuator's index in the compiled model");
  if (!r.schema_mode() && s.joint.has_value() == s.index.has_value()) {
    r.context().ErrorAtPath(r.path(), "an actuator is chosen by one of joint or index",
                            s.joint ? "both" : "neither", "{joint: J} or {index: N}");
  }
}

// An actuator: its name, or {joint: J}, or {index: N}.
Spec<ActuatorRef> Actuator() {
  const Spec<std::string> name = Name();
  const Spec<ActuatorSelector> selector =
      ObjectOf<ActuatorSelector>("ActuatorSelector", ParseActuatorSelector);
  Spec<ActuatorRef> spec;
  spec.read = [name, selector](Context& ctx, const YAML::Node& node,
                               const std::string& path) -> std::optional<ActuatorRef> {
    if (node.IsMap()) {
      const std::optional<ActuatorSelector> s = selector.read(ctx, node, path);
      if (!s) return std::nullopt;
      return ActuatorRef{{}, s->joint, s->index};
    }
    if (node.IsScalar() && !std::regex_match(node.Scalar(), std::regex(patterns::kIdentifier))) {
      const bool digits = !node.Scalar().empty() &&
                          node.Scalar().find_first_not_of("0123456789") == std::string::npos;
      ctx.Error(
          node, path, "malformed actuator", "\"" + node.Scalar() + "\"",
          "an actuator name (letters, digits, _./-), {joint: J} or {index: N}",
          digits ? "an actuator chosen by index is written {index: " + node.Scalar() + "}" : "");
      return std::nullopt;
    }
    std::optional<std::string> n = name.read(ctx, node, path);
    if (!n) return std::nullopt;
    return ActuatorRef{*n, std::nullopt, std::nullopt};
  };
  spec.schema = [name, selector](Context& ctx) {
    return nlohmann::json{{"oneOf", {name.schema(ctx), selector.schema(ctx)}}};
  };
  return spec;
}

void ParseDof(ObjectReader& r, ActionDof& d) {
  r.Required("joint", d.joint, Name());
  r.Required("actuator", d.actuator, Actuator(),
             "the MJCF actuator: its name, {joint: J} (the one driving J) or {index: N}");
  r.Default("scale", d.scale, Number(), "ctrl = scale * action + offset");
  r.Default("offset", d.offset, Number());
  r.Optional("gripper_convention", d.gripper_convention, Enum(GripperConventions()));
  r.Optional("mirrored_by", d.mirrored_by, Actuator(),
             "a second actuator driven with the negated ctrl (a finger pair driven +g and -g)");
}

const EnumSet& ControllerFrames() {
  static const EnumSet kSet{"controller frame", {"base", "world", "ee"}};
  return kSet;
}
const EnumSet& RotationForms() {
  static const EnumSet kSet{"rotation form", {"axis_angle", "rpy", "quaternion", "rot6d", "none"}};
  return kSet;
}

void ParseController(ObjectReader& r, CartesianController& c) {
  r.Default("type", c.type, Enum(EnumSet{"controller type", {"differential_ik", "mocap_weld"}}),
            "differential_ik: damped least squares onto a joint_position group's servos; "
            "mocap_weld: moves a mocap body welded to the hand (Meta-World)");
  r.Default("drives_group", c.drives_group, Integer({.minimum = 0, .maximum = 5}),
            "differential_ik: the joint_position group whose actuators it drives");
  r.Optional("mocap_body", c.mocap_body, Name(), "mocap_weld: the mocap body it moves");
  r.Optional("mocap_quat", c.mocap_quat, ListOf(Number(), {.min_items = 4}),
             "mocap_weld: the mocap body's orientation, written every step (w x y z)");
  r.Required("site", c.site, Name(), "the MJCF site whose pose is commanded");
  r.Required("frame", c.frame, Enum(ControllerFrames()),
             "base (frame_body), world, or ee (the site; deltas only)");
  r.Optional("frame_body", c.frame_body, Name(), "the MJCF body of frame base");
  r.Required("rotation", c.rotation, Enum(RotationForms()),
             "deltas: axis_angle, rpy or none; poses: quaternion, axis_angle, rot6d or none");
  r.Default("position_scale", c.position_scale, Number({.exclusive_minimum = 0.0}),
            "metres per action unit");
  r.Default("rotation_scale", c.rotation_scale, Number({.exclusive_minimum = 0.0}),
            "radians per action unit");
  r.Optional("action_clip", c.action_clip, Number({.exclusive_minimum = 0.0}),
             "each action value is clipped to +-this before scaling");
  r.Default("damping", c.damping, Number({.exclusive_minimum = 0.0}), "DLS lambda");
  r.Default("rotation_weight", c.rotation_weight, Number({.exclusive_minimum = 0.0}),
            "metres per radian where position and rotation errors mix");
  r.Default("iterations", c.iterations, Integer({.minimum = 1, .maximum = 50}),
            "DLS iterations per control step");
  r.Default("max_joint_step", c.max_joint_step, Number({.exclusive_minimum = 0.0}),
            "rad (or m) per joint per control step");
  r.Default("nullspace_gain", c.nullspace_gain, Number({.minimum = 0.0, .maximum = 1.0}),
            "pull toward the posture in the Jacobian's null space, per iteration");
  r.Optional("posture", c.posture, ListOf(Number(), {.min_items = 1}),
             "the null-space pull's joint values, one per driven joint; default qpos0");
  r.Default("gravity_feedforward", c.gravity_feedforward, Boolean(),
            "add qfrc_bias / kp to each target (a position servo's droop under gravity)");
  r.Default("convention", c.convention, String({.max_length = 300}),
            "the convention the group follows, and its source");
}

void ParseGroup(ObjectReader& r, ActionGroup& g) {
  r.Required("group", g.group, Integer({.minimum = 0, .maximum = 5}), "the MJCF actuator group");
  r.Required("control_mode", g.control_mode, Enum(ControlModes()));
  r.Required("vla_action_key", g.vla_action_key, String({.min_length = 1}));
  r.Required("n_dof", g.n_dof, Integer({.minimum = 1}));
  r.Default("dofs", g.dofs, ListOf(ObjectOf<ActionDof>("ActionDof", ParseDof)),
            "one entry per action dimension, in action order; none on a cartesian group");
  r.Optional("controller", g.controller,
             ObjectOf<CartesianController>("CartesianController", ParseController),
             "cartesian groups only: the controller that turns their commands into joint targets");
  r.Default("arithmetic", g.arithmetic, Enum(EnumSet{"arithmetic", {"float64", "float32"}}),
            "float32: the action rounded to float32 and mapped in float32, as NumPy 2 maps a "
            "float32 action");
}

void ParseState(ObjectReader& r, StateDescription& s) {
  r.Default("vla_feature_key", s.vla_feature_key, String({.min_length = 1}));
  r.Required("group", s.group, Integer({.minimum = 0, .maximum = 5}),
             "the state is this group's joints in its action units");
}

void ParseRobotFields(ObjectReader& r, RobotDescription& robot) {
  r.Default("schema_version", robot.schema_version, String({.constant = "0.1"}));
  r.Required("name", robot.name, Name());
  r.Required("description", robot.description, String({.min_length = 1, .max_length = 500}));
  r.Required("embodiment_kind", robot.embodiment_kind, Enum(EmbodimentKinds()));
  r.Required("embodiment_tags", robot.embodiment_tags, ListOf(Name(), {.min_items = 1}),
             "open tags; a canonical robot carries its embodiment's tag");
  r.Default("mjcf", robot.mjcf, String({.min_length = 1}),
            "the robot's MJCF, relative to this file's folder; omitted by a robot file of scenes "
            "another project ships, whose tasks name them (task.yaml scene)");
  r.Default("actuator_groups", robot.actuator_groups,
            Enum(EnumSet{"actuator group source", {"mjcf", "robot_file"}}),
            "mjcf: a group is the MJCF actuators of its number; robot_file: the actuators listed "
            "here (a reference scene whose actuators carry no groups)");
  r.Required("joints", robot.joints,
             ListOf(ObjectOf<JointDescription>("Joint", ParseJoint), {.min_items = 1}));
  r.Default("cameras", robot.cameras, ListOf(ObjectOf<CameraDescription>("Camera", ParseCamera)));
  r.Required("action_groups", robot.action_groups,
             ListOf(ObjectOf<ActionGroup>("ActionGroup", ParseGroup), {.min_items = 1}));
  r.Optional("state", robot.state, ObjectOf<StateDescription>("State", ParseState));
  r.Default("capabilities", robot.capabilities, MapOf(Enum(CapabilityFlags()), AnyScalar()));
}

template <typename T, typename Key>
void CheckUnique(Context& ctx, const std::vector<T>& items, Key key, const std::string& list,
                 const char* what) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string k = key(items[i]);
    if (!seen.insert(k).second) {
      ctx.ErrorAtPath(list + "[" + std::to_string(i) + "]", std::string("duplicate ") + what,
                      "'" + k + "'", "each " + std::string(what) + " once");
    }
  }
}

}  // namespace

std::string ActuatorRef::Describe() const {
  if (joint) return "the actuator driving joint '" + *joint + "'";
  if (index) return "actuator #" + std::to_string(*index);
  return "actuator " + name;
}

std::int64_t CartesianController::ActionDim() const {
  std::int64_t rotation_dim = 3;
  if (rotation == "none") rotation_dim = 0;
  if (rotation == "quaternion") rotation_dim = 4;
  if (rotation == "rot6d") rotation_dim = 6;
  return 3 + rotation_dim;
}

std::string DescribeController(const ActionGroup& g, const RobotDescription& robot) {
  if (!g.controller) return "";
  const CartesianController& c = *g.controller;
  std::ostringstream out;
  if (c.type == "mocap_weld") {
    out << "mocap weld: mocap body " << c.mocap_body.value_or("?") << " moves by "
        << c.position_scale << " m per unit";
    if (c.action_clip) out << ", actions clipped to +-" << *c.action_clip;
    if (g.arithmetic == "float32") out << ", in float32";
    out << "; site " << c.site << " reports the pose";
    return out.str();
  }
  out << "differential IK (damped least squares, lambda " << c.damping << ", " << c.iterations
      << " iterations) at site " << c.site << " onto group " << c.drives_group << "'s "
      << robot.MovedJoints(g).size() << " joints; frame " << c.frame;
  if (c.frame_body) out << " (" << *c.frame_body << ")";
  out << "; rotation " << c.rotation << "; " << c.position_scale << " m";
  if (c.rotation != "none") out << " and " << c.rotation_scale << " rad";
  out << " per unit";
  if (c.action_clip) out << ", actions clipped to +-" << *c.action_clip;
  out << "; <= " << c.max_joint_step << " rad per joint per step, clamped to joint ranges";
  if (c.nullspace_gain > 0) {
    out << "; null-space pull to " << (c.posture ? "its posture" : "qpos0") << ", gain "
        << c.nullspace_gain;
  }
  if (c.gravity_feedforward) out << "; gravity feed-forward";
  return out.str();
}

std::vector<std::string> RobotDescription::MovedJoints(const ActionGroup& g) const {
  if (!g.controller) return g.joint_order();
  if (g.controller->type == "mocap_weld") return {};  // it moves a mocap body, no joint
  const ActionGroup* driven = FindGroup(g.controller->drives_group);
  return driven != nullptr && !driven->controller ? driven->joint_order()
                                                  : std::vector<std::string>{};
}

std::vector<std::string> ActionGroup::joint_order() const {
  std::vector<std::string> order;
  for (const ActionDof& d : dofs) order.push_back(d.joint);
  return order;
}

const JointDescription* RobotDescription::FindJoint(std::string_view n) const {
  for (const auto& j : joints) {
    if (j.name == n) return &j;
  }
  return nullptr;
}
const CameraDescription* RobotDescription::FindCamera(std::string_view n) const {
  for (const auto& c : cameras) {
    if (c.name == n) return &c;
  }
  return nullptr;
}
const ActionGroup* RobotDescription::FindGroup(std::int64_t group) const {
  for (const auto& g : action_groups) {
    if (g.group == group) return &g;
  }
  return nullptr;
}

LoadedRobot ParseRobot(const YamlDocument& document) {
  LoadedRobot loaded;
  loaded.file = document.file;
  Context ctx(document.file);
  ObjectReader reader(ctx, document.root, "");
  RobotDescription& robot = loaded.robot;
  ParseRobotFields(reader, robot);
  reader.Finish();

  CheckUnique(
      ctx, robot.joints, [](const auto& j) { return j.name; }, "joints", "joint");
  CheckUnique(
      ctx, robot.cameras, [](const auto& c) { return c.name; }, "cameras", "camera");
  CheckUnique(
      ctx, robot.action_groups, [](const auto& g) { return std::to_string(g.group); },
      "action_groups", "group");
  std::set<std::string> actuators;  // by description: a name, a joint or an index once each
  for (std::size_t gi = 0; gi < robot.action_groups.size(); ++gi) {
    const ActionGroup& g = robot.action_groups[gi];
    const std::string gp = "action_groups[" + std::to_string(gi) + "]";
    const bool cartesian = IsCartesianMode(g.control_mode);
    if (cartesian != g.controller.has_value()) {
      ctx.ErrorAtPath(gp + (cartesian ? ".control_mode" : ".controller"),
                      cartesian ? "a cartesian group needs a controller"
                                : "only cartesian groups have a controller",
                      g.control_mode,
                      cartesian ? "controller: {drives_group, site, frame, ...}"
                                : "cartesian_delta or cartesian_pose");
    }
    if (g.controller) {
      const CartesianController& c = *g.controller;
      const std::string cp = gp + ".controller";
      if (g.control_mode != "cartesian_delta" && g.control_mode != "cartesian_pose") {
        ctx.ErrorAtPath(gp + ".control_mode", "no controller realises this cartesian mode",
                        g.control_mode, "cartesian_delta or cartesian_pose");
      }
      if (!g.dofs.empty()) {
        ctx.ErrorAtPath(gp + ".dofs",
                        "a cartesian group lists no dofs: its controller drives "
                        "group " +
                            std::to_string(c.drives_group) + "'s",
                        std::to_string(g.dofs.size()) + " dofs", "no dofs");
      }
      if (g.n_dof != c.ActionDim()) {
        ctx.ErrorAtPath(
            gp + ".n_dof", "n_dof differs from the controller's action", std::to_string(g.n_dof),
            std::to_string(c.ActionDim()) + " (3 position + rotation '" + c.rotation + "')");
      }
      if (c.type == "mocap_weld") {
        if (!c.mocap_body) {
          ctx.ErrorAtPath(cp + ".mocap_body", "a mocap_weld controller names its mocap body",
                          "nothing", "mocap_body: the MJCF mocap body welded to the hand");
        }
        if (c.mocap_quat && c.mocap_quat->size() != 4) {
          ctx.ErrorAtPath(cp + ".mocap_quat", "a quaternion has four values",
                          std::to_string(c.mocap_quat->size()) + " values", "[w, x, y, z]");
        }
        if (g.control_mode != "cartesian_delta" || c.rotation != "none" || c.frame != "world") {
          ctx.ErrorAtPath(cp, "a mocap_weld controller takes a position delta in the world",
                          g.control_mode + ", rotation " + c.rotation + ", frame " + c.frame,
                          "cartesian_delta, rotation none, frame world");
        }
        if (g.n_dof != c.ActionDim()) {
          ctx.ErrorAtPath(gp + ".n_dof", "n_dof differs from the controller's action",
                          std::to_string(g.n_dof), std::to_string(c.ActionDim()));
        }
        continue;
      }
      const ActionGroup* driven = robot.FindGroup(c.drives_group);
      if (driven == nullptr || driven->control_mode != "joint_position" || driven->controller) {
        ctx.ErrorAtPath(
            cp + ".drives_group", "the controller must drive a joint_position group",
            std::to_string(c.drives_group),
            driven ? "group " + std::to_string(c.drives_group) + " is " + driven->control_mode
                   : "one of the action_groups' group numbers");
      }
      if (driven != nullptr && c.posture &&
          static_cast<std::int64_t>(c.posture->size()) != driven->n_dof) {
        ctx.ErrorAtPath(cp + ".posture", "one posture value per driven joint",
                        std::to_string(c.posture->size()) + " values",
                        std::to_string(driven->n_dof) + " (group " +
                            std::to_string(c.drives_group) + "'s joints)");
      }
      if (c.frame == "base" && !c.frame_body) {
        ctx.ErrorAtPath(cp + ".frame_body", "frame base needs the base body", "nothing",
                        "frame_body: the MJCF body of the robot's base");
      }
      const bool delta = g.control_mode == "cartesian_delta";
      const std::set<std::string> forms =
          delta ? std::set<std::string>{"axis_angle", "rpy", "none"}
                : std::set<std::string>{"quaternion", "axis_angle", "rot6d", "none"};
      if (forms.count(c.rotation) == 0) {
        ctx.ErrorAtPath(
            cp + ".rotation", "rotation form not offered for " + g.control_mode, c.rotation,
            delta ? "axis_angle, rpy or none" : "quaternion, axis_angle, rot6d or none");
      }
      if (!delta && c.frame == "ee") {
        ctx.ErrorAtPath(cp + ".frame", "an absolute pose cannot be in the moving ee frame", "ee",
                        "base or world");
      }
      continue;
    }
    if (g.dofs.empty()) {
      ctx.ErrorAtPath(gp + ".dofs", "a group without a controller lists its dofs", "none",
                      "one dof per action dimension");
    }
    if (static_cast<std::int64_t>(g.dofs.size()) != g.n_dof) {
      ctx.ErrorAtPath(gp + ".n_dof", "n_dof differs from the number of dofs",
                      std::to_string(g.n_dof), std::to_string(g.dofs.size()) + " (dofs listed)");
    }
    for (std::size_t di = 0; di < g.dofs.size(); ++di) {
      const ActionDof& d = g.dofs[di];
      const std::string dp = gp + ".dofs[" + std::to_string(di) + "]";
      if (!robot.FindJoint(d.joint)) {
        std::vector<std::string> names;
        for (const auto& j : robot.joints) names.push_back(j.name);
        const std::string near = ClosestMatch(d.joint, names);
        ctx.ErrorAtPath(dp + ".joint", "unknown joint", "'" + d.joint + "'",
                        "a joint declared under joints",
                        near.empty() ? "" : "did you mean '" + near + "'?");
      }
      if (!actuators.insert(d.actuator.Describe()).second) {
        ctx.ErrorAtPath(dp + ".actuator", "actuator bound twice", d.actuator.Describe(),
                        "each actuator in one dof of one group");
      }
      if (d.mirrored_by && !actuators.insert(d.mirrored_by->Describe()).second) {
        ctx.ErrorAtPath(dp + ".mirrored_by", "actuator bound twice", d.mirrored_by->Describe(),
                        "each actuator in one dof of one group");
      }
      if (d.scale == 0.0) {
        ctx.ErrorAtPath(dp + ".scale", "scale must not be zero", "0", "a non-zero factor");
      }
    }
  }
  if (robot.state && !robot.FindGroup(robot.state->group)) {
    ctx.ErrorAtPath("state.group", "state names an undeclared action group",
                    std::to_string(robot.state->group), "one of the action_groups' group numbers");
  }
  // The MJCF must stay inside the robot's folder (untrusted input: no path escapes).
  const std::filesystem::path mjcf(robot.mjcf);
  bool escapes = mjcf.is_absolute();
  for (const auto& part : mjcf) escapes = escapes || part == "..";
  if (!robot.mjcf.empty() && escapes) {
    ctx.ErrorAtPath("mjcf", "MJCF path leaves the robot's folder", "'" + robot.mjcf + "'",
                    "a relative path inside " + loaded.file.parent_path().string());
  } else if (!robot.mjcf.empty()) {
    loaded.mjcf_path = (loaded.file.parent_path() / mjcf).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(loaded.mjcf_path, ec)) {
      ctx.ErrorAtPath("mjcf", "MJCF file not found", loaded.mjcf_path.string(), "an existing file");
    }
  }
  ctx.ThrowIfErrors();
  return loaded;
}

LoadedRobot LoadRobot(const std::filesystem::path& file) { return ParseRobot(LoadYamlFile(file)); }

nlohmann::json RobotJsonSchema() {
  Context ctx = Context::ForSchema();
  RobotDescription robot;
  ObjectReader reader(ctx, YAML::Node(), "");
  ParseRobotFields(reader, robot);
  nlohmann::json out = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
                        {"$id", "https://rsim.dev/schema/robot-0.1.json"},
                        {"title", "rsim robot description (scenes/<embodiment>/robot.yaml)"}};
  out.update(reader.TakeSchema());
  out["$defs"] = ctx.defs();
  return out;
}

}  // namespace rsim::manifest
