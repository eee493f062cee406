#include "manifest/manifest.h"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "core/confined_folder.h"
#include "manifest/field_reader.h"
#include "manifest/patterns.h"
#include "manifest/vocabulary.h"

namespace rsim::manifest {
namespace {

// ---- field specs shared by several fields ----

Spec<std::string> Text() { return String({.min_length = 1}); }
Spec<std::string> HubId() {
  return String({.pattern = patterns::kHubId, .expected = patterns::kHubIdText});
}
Spec<std::string> DatasetUri() {
  return String({.pattern = patterns::kDatasetUri, .expected = patterns::kDatasetUriText});
}
Spec<std::int64_t> PositiveInt() { return Integer({.exclusive_minimum = 0}); }
Spec<double> PositiveNumber() { return Number({.exclusive_minimum = 0.0}); }

// weights_uri: the schema pattern, with a specific message for each way a URI goes wrong.
Spec<std::string> WeightsUri() {
  Spec<std::string> base =
      String({.pattern = patterns::kWeightsUri, .expected = patterns::kWeightsUriText});
  Spec<std::string> spec = base;
  spec.read = [base](Context& ctx, const YAML::Node& node,
                     const std::string& path) -> std::optional<std::string> {
    if (node.IsScalar() && ResolveScalar(node) == ScalarKind::kString) {
      const std::string& uri = node.Scalar();
      auto fail = [&](std::string what) {
        ctx.Error(node, path, std::move(what), Describe(node), patterns::kWeightsUriText);
        return std::nullopt;
      };
      if (uri.rfind("local://", 0) == 0) {
        const std::string rest = uri.substr(8);
        if (rest.empty()) return fail("empty local path");
        if (rest.front() == '/')
          return fail("absolute local path (local paths are relative to the skill folder)");
        std::istringstream parts(rest);
        for (std::string part; std::getline(parts, part, '/');) {
          if (part == "..") return fail("local path leaves the skill folder");
        }
      } else if (uri.rfind("hf://", 0) != 0) {
        const std::size_t scheme = uri.find("://");
        return fail(scheme == std::string::npos
                        ? "not a URI"
                        : "unsupported scheme '" + uri.substr(0, scheme) + "'");
      }
    }
    return base.read(ctx, node, path);
  };
  return spec;
}

// ---- object parse functions (one per block; the schema is generated from these) ----

void ParsePolicyServer(ObjectReader& r, PolicyServer& s) {
  r.Required("url", s.url,
             String({.pattern = patterns::kWebSocketUrl, .expected = patterns::kWebSocketUrlText}));
  r.Optional(
      "mapping", s.mapping,
      String({.pattern = "^[a-z][a-z0-9_]*$", .expected = "a mapping name such as aloha_sim"}),
      "the observation mapping (policies/remote_policy.cc; rsim run --help lists them); "
      "default: the embodiment's");
}

// policy_extras: free-form, for each runtime's own keys, except `server`, which rsim reads and
// so checks (file:line:col like every other field).
Spec<nlohmann::json> PolicyExtras() {
  const Spec<nlohmann::json> any = AnyMapping();
  const Spec<PolicyServer> server = ObjectOf<PolicyServer>("PolicyServer", ParsePolicyServer);
  Spec<nlohmann::json> spec;
  spec.read = [any, server](Context& ctx, const YAML::Node& node,
                            const std::string& path) -> std::optional<nlohmann::json> {
    std::optional<nlohmann::json> extras = any.read(ctx, node, path);
    if (!extras) return std::nullopt;
    const YAML::Node declared = node["server"];
    if (declared.IsDefined() && !declared.IsNull() &&
        !server.read(ctx, declared, path + ".server")) {
      return std::nullopt;
    }
    return extras;
  };
  spec.schema = [server](Context& ctx) {
    return nlohmann::json{{"type", "object"}, {"properties", {{"server", server.schema(ctx)}}}};
  };
  return spec;
}

void ParseSensor(ObjectReader& r, SensorRequirement& s) {
  r.Required("modality", s.modality, Enum(SensorModalities()));
  r.Optional("vla_feature_key", s.vla_feature_key, Text(),
             "the observation key the policy reads, e.g. observation.images.top");
  r.Optional("min_width", s.min_width, PositiveInt(), "minimum image width in pixels");
  r.Optional("min_height", s.min_height, PositiveInt(), "minimum image height in pixels");
  r.Default("count", s.count, Integer({.minimum = 1}), "how many sensors (unkeyed only)");
}

void ParseSemantics(ObjectReader& r, ControlModeSemantics& s) {
  r.Required("mode", s.mode, Enum(ControlModeKinds()));
  r.Optional("gripper_convention", s.gripper_convention, Enum(GripperConventions()),
             "required for gripper kinds, forbidden otherwise");
  r.Optional("joint_order", s.joint_order, ListOf(Text()));
  r.Optional("reference_frame", s.reference_frame, Text(),
             "required for cartesian kinds, forbidden otherwise");
}

void ParseActuator(ObjectReader& r, ActuatorRequirement& a) {
  r.Required("kind", a.kind, Enum(ControlModes()));
  r.Optional("n_dof", a.n_dof, PositiveInt(),
             "filled from the robot for canonical embodiments; required for custom");
  r.Optional("vla_action_key", a.vla_action_key, Text(),
             "filled from the robot for canonical embodiments; required for custom");
  r.Required("control_mode_semantics", a.control_mode_semantics,
             ObjectOf<ControlModeSemantics>("ControlModeSemantics", ParseSemantics));
}

void ParseEmbodimentExtra(ObjectReader& r, EmbodimentExtra& e) {
  r.Required(
      "sensors", e.sensors,
      ListOf(ObjectOf<SensorRequirement>("SensorRequirement", ParseSensor), {.min_items = 1}));
  r.Required("actuators", e.actuators,
             ListOf(ObjectOf<ActuatorRequirement>("ActuatorRequirement", ParseActuator),
                    {.min_items = 1}));
}

void ParseLatency(ObjectReader& r, LatencyBudget& l) {
  r.Required("per_chunk_ms", l.per_chunk_ms, PositiveNumber());
  r.Optional("warmup_ms", l.warmup_ms, PositiveNumber());
  r.Optional("load_ms", l.load_ms, PositiveNumber());
  r.Optional("max_execution_s", l.max_execution_s, PositiveNumber());
}

void ParseQuantization(ObjectReader& r, QuantizationConfig& q) {
  r.Default("dtype", q.dtype, Enum(QuantizationDtypes()));
  r.Default("backend", q.backend, Enum(QuantizationBackends()));
  r.Default("per_channel", q.per_channel, Boolean());
  r.Optional("calibration_dataset", q.calibration_dataset, Text());
  r.Default("extra", q.extra, AnyMapping());
}

void ParseProcessors(ObjectReader& r, Processors& p) {
  const Spec<std::string> uri =
      String({.pattern = patterns::kProcessorUri, .expected = patterns::kProcessorUriText});
  r.Required("preprocessor_uri", p.preprocessor_uri, uri);
  r.Required("postprocessor_uri", p.postprocessor_uri, uri);
}

void ParseImagePreprocessing(ObjectReader& r, ImagePreprocessing& p) {
  r.Default("flip_180", p.flip_180, Boolean());
  r.Default("flip_vertical", p.flip_vertical, Boolean());
  r.Default("input_template", p.input_template, Text());
  r.Default("aliases", p.aliases, MapOf(Text(), Text()));
  r.Optional("norm_tag", p.norm_tag, Text());
  r.Optional("image_max_crops", p.image_max_crops, Integer({.minimum = 1}));
}

void ParseBindings(ObjectReader& r, StateContractBindings& b) {
  r.Optional("eef_frame", b.eef_frame, Text());
  r.Optional("base_frame", b.base_frame, Text());
  r.Default("world_frame", b.world_frame, Text());
  r.Default("gripper_qpos_joints", b.gripper_qpos_joints, ListOf(Text()));
  r.Default("quaternion_convention", b.quaternion_convention, Enum(QuaternionConventions()));
}

void ParseStateContract(ObjectReader& r, StateContract& s) {
  r.Optional("layout", s.layout, Enum(StateLayouts()));
  r.Optional("dim", s.dim, PositiveInt());
  r.Optional("bindings", s.bindings,
             ObjectOf<StateContractBindings>("StateContractBindings", ParseBindings));
}

void ParseSlot(ObjectReader& r, ActionSlot& s) {
  r.Required("range", s.range, ListOf(Integer({.minimum = 0}), {.min_items = 2}),
             "[lo, hi], inclusive indices into the action vector");
  r.Optional("control_mode", s.control_mode, Enum(ControlModes()));
  r.Default("discard", s.discard, Boolean());
  r.Optional("ee", s.ee, Text());
  r.Optional("frame", s.frame, Text());
  r.Optional("joint_names", s.joint_names, ListOf(Text()));
}

void ParseActionContract(ObjectReader& r, ActionContract& a) {
  r.Required("dim", a.dim, PositiveInt());
  r.Optional("representation", a.representation, Enum(ActionRepresentations()));
  r.Optional("slots", a.slots, ListOf(ObjectOf<ActionSlot>("ActionSlot", ParseSlot)));
}

void ParseRos(ObjectReader& r, RosIntegration& ros) {
  r.Required("package", ros.package, Text());
  r.Required("interface_type", ros.interface_type, Text());
  r.Required("interface_name", ros.interface_name,
             String({.pattern = "^/.*$", .expected = "a ROS path starting with '/'"}));
  r.Optional("default_goal_json", ros.default_goal_json, String(), "a JSON object, as text");
  r.Optional("result_trajectory_field", ros.result_trajectory_field, Text());
  r.Default("ros_dependencies", ros.ros_dependencies, ListOf(Text()));
  r.Optional("goal_builder", ros.goal_builder, Enum(GoalBuilders()));
}

void ParseDetector(ObjectReader& r, DetectorContract& d) {
  r.Required("labels", d.labels, ListOf(Text(), {.min_items = 1}));
  r.Optional("input_size", d.input_size, PositiveInt());
  r.Optional("score_threshold", d.score_threshold, Number({.minimum = 0.0, .maximum = 1.0}));
  r.Optional("engine", d.engine, Text());
  r.Optional("mode", d.mode, Text());
  r.Optional("max_side", d.max_side, PositiveInt());
}

void ParseReward(ObjectReader& r, RewardContract& w) {
  r.Optional("frame_window_s", w.frame_window_s, PositiveNumber());
  r.Optional("target_fps", w.target_fps, PositiveNumber());
  r.Optional("progress_range", w.progress_range, ListOf(Number(), {.min_items = 2}), "[min, max]");
  r.Optional("check_floor", w.check_floor, Number());
  r.Optional("success_threshold", w.success_threshold, Number());
  r.Optional("num_bins", w.num_bins, PositiveInt());
}

void ParsePlaybook(ObjectReader& r, PlaybookContract& p) {
  r.Required("trigger", p.trigger, Text());
  r.Required("body_uri", p.body_uri, Text());
  r.Required("composes_tools", p.composes_tools, ListOf(Text(), {.min_items = 1}));
  r.Required("done_predicate", p.done_predicate, Text());
  r.Required("max_steps", p.max_steps, PositiveInt());
}

void ParseManifestFields(ObjectReader& r, Manifest& m,
                         const std::vector<std::string>& benchmark_keys,
                         const std::vector<std::string>& embodiments) {
  r.Default("schema_version", m.schema_version, String({.constant = "0.1"}),
            "the string \"0.1\" (a YAML float 0.1 is refused)");
  r.Required("name", m.name, HubId(), "Hub-style id owner/repo");
  r.Required("version", m.version,
             String({.pattern = patterns::kSemVer, .expected = patterns::kSemVerText}),
             "package version (not the weights')");
  r.Default("license", m.license, Enum(LicensePostures()));
  r.Default("role", m.role, Enum(Roles()));
  r.Required("kind", m.kind, Enum(SkillKinds()));
  r.Optional("model_family", m.model_family, Enum(ModelFamilies()));
  r.Default("embodiment_tags", m.embodiment_tags, ListOf(Enum(EmbodimentTags(embodiments))),
            "non-empty: rsim's embodiments, custom (with embodiment_extra) or any");
  r.Optional("embodiment_extra", m.embodiment_extra,
             ObjectOf<EmbodimentExtra>("EmbodimentExtra", ParseEmbodimentExtra),
             "the sensor and actuator surface of a custom embodiment (ADR-0013)");
  r.Default("capabilities_required", m.capabilities_required,
            MapOf(Enum(CapabilityFlags()), AnyScalar()));
  r.Default("sensors_required", m.sensors_required,
            ListOf(ObjectOf<SensorRequirement>("SensorRequirement", ParseSensor)));
  r.Default("actuators_required", m.actuators_required,
            ListOf(ObjectOf<ActuatorRequirement>("ActuatorRequirement", ParseActuator)),
            "at least one for actuating kinds (vla, ros_action, ros_service)");
  r.Default("runtime", m.runtime, Enum(Runtimes()));
  r.Default("quantization", m.quantization,
            ObjectOf<QuantizationConfig>("QuantizationConfig", ParseQuantization));
  r.Optional("weights_uri", m.weights_uri, WeightsUri());
  r.Required("chunk_size", m.chunk_size, PositiveInt(), "actions per policy call");
  r.Required("latency_budget", m.latency_budget,
             ObjectOf<LatencyBudget>("LatencyBudget", ParseLatency));
  r.Optional("min_vram_gb", m.min_vram_gb, MapOf(Enum(QuantizationDtypes()), PositiveNumber()));
  r.Optional("fallback_skill_id", m.fallback_skill_id, HubId());
  r.Default("benchmarks", m.benchmarks,
            MapOf(Enum(EnumSet{"benchmark suite", benchmark_keys}),
                  Number({.minimum = 0.0, .maximum = 1.0})),
            "suite id -> the suite's score in [0, 1] (its success rate or average max reward); "
            "keys are rsim suites (eval/suites) or "
            "OpenRAL benchmark names");
  r.Default("evaluated_tasks", m.evaluated_tasks, ListOf(Text()));
  r.Optional("sim_env_control_mode", m.sim_env_control_mode, Text());
  r.Default("policy_extras", m.policy_extras, PolicyExtras(),
            "free-form per runtime; `server` declares a served policy");
  if (m.policy_extras.contains("server") && m.policy_extras["server"].is_object() &&
      m.policy_extras["server"].value("url", nlohmann::json()).is_string()) {
    const nlohmann::json& server = m.policy_extras["server"];
    m.policy_server = PolicyServer{server["url"].get<std::string>(), std::nullopt};
    if (server.contains("mapping") && server["mapping"].is_string()) {
      m.policy_server->mapping = server["mapping"].get<std::string>();
    }
  }
  r.Optional("paper_url", m.paper_url,
             String({.pattern = patterns::kHttpUrl, .expected = patterns::kHttpUrlText}));
  r.Optional("dataset_uri", m.dataset_uri, DatasetUri());
  r.Optional("source_repo", m.source_repo, DatasetUri());
  r.Required("description", m.description, String({.min_length = 1, .max_length = 500}));
  r.Required("actions", m.actions, ListOf(Enum(SkillActions()), {.min_items = 1}));
  r.Default("objects", m.objects, ListOf(Text()));
  r.Default("scenes", m.scenes, ListOf(Text()));
  r.Optional("envelope", m.envelope, AnyMapping(),
             "safety envelope; enforced by the safety layer, stored as written");
  r.Optional("processors", m.processors, ObjectOf<Processors>("Processors", ParseProcessors),
             "optional for every family (ADR-0013 §5), checked when present");
  r.Optional("image_preprocessing", m.image_preprocessing,
             ObjectOf<ImagePreprocessing>("ImagePreprocessing", ParseImagePreprocessing));
  r.Optional("state_contract", m.state_contract,
             ObjectOf<StateContract>("StateContract", ParseStateContract));
  r.Optional("action_contract", m.action_contract,
             ObjectOf<ActionContract>("ActionContract", ParseActionContract));
  r.Optional("n_action_steps", m.n_action_steps, PositiveInt(),
             "actions executed per policy call; at most chunk_size");
  r.Optional("starting_pose", m.starting_pose, ListOf(Number()));
  r.Optional("ros_integration", m.ros_integration,
             ObjectOf<RosIntegration>("RosIntegration", ParseRos));
  r.Optional("detector", m.detector, ObjectOf<DetectorContract>("DetectorContract", ParseDetector));
  r.Optional("reward", m.reward, ObjectOf<RewardContract>("RewardContract", ParseReward));
  r.Optional("playbook", m.playbook, ObjectOf<PlaybookContract>("PlaybookContract", ParsePlaybook));
  r.Optional("reward_rskill_name", m.reward_rskill_name, Text());
  r.Optional("goal_params_schema", m.goal_params_schema, AnyMapping());
}

// ---- cross-field rules (reported after every field error, all of them) ----

class CrossChecks {
 public:
  CrossChecks(Context& ctx, ObjectReader& top, const Manifest& m, const ManifestContext& mc,
              const std::filesystem::path& skill_dir)
      : ctx_(ctx),
        top_(top),
        m_(m),
        mc_(mc),
        skill_dir_(skill_dir),
        field_errors_(ctx.diagnostics().size()) {}

  std::filesystem::path local_weights;

  void Run() {
    Identity();
    Embodiment();
    Actuators();
    KindRules();
    Weights();
    Contracts();
    Blocks();
  }

 private:
  // Top-level key of a field path: "actuators_required[0].kind" -> "actuators_required".
  static std::string TopKey(const std::string& path) {
    return path.substr(0, path.find_first_of(".["));
  }

  // Cross-field errors about a field that already failed on its own would only repeat it.
  void Fail(const std::string& path, std::string what, std::string got = {},
            std::string expected = {}, std::string hint = {}) {
    const std::string key = TopKey(path);
    for (std::size_t i = 0; i < field_errors_; ++i) {
      if (TopKey(ctx_.diagnostics()[i].path) == key) return;
    }
    ctx_.ErrorAtPath(path, std::move(what), std::move(got), std::move(expected), std::move(hint));
  }
  bool Present(std::string_view key) const { return top_.Has(key); }

  void Identity() {
    if (m_.fallback_skill_id && *m_.fallback_skill_id == m_.name) {
      Fail("fallback_skill_id", "fallback_skill_id cannot equal the skill's own name",
           "'" + m_.name + "'", "another skill's id");
    }
  }

  void Embodiment() {
    if (!Present("embodiment_tags") || m_.embodiment_tags.empty()) {
      Fail("embodiment_tags", "embodiment_tags must be non-empty",
           Present("embodiment_tags") ? "[]" : "nothing",
           "at least one tag: an rsim embodiment, custom, or any",
           "declare the embodiments this skill runs on, or [any] for robot-agnostic skills");
    }
    const bool custom = std::count(m_.embodiment_tags.begin(), m_.embodiment_tags.end(), "custom");
    if (custom && !m_.embodiment_extra) {
      Fail("embodiment_tags", "embodiment_tags contains 'custom' but embodiment_extra is not set",
           {}, "an embodiment_extra block declaring the custom rig's sensors and actuators");
    }
    if (!custom && m_.embodiment_extra) {
      Fail("embodiment_extra", "embodiment_extra is set but 'custom' is not in embodiment_tags", {},
           "embodiment_extra only together with the 'custom' tag");
    }
    if (!custom) return;
    auto need_explicit = [&](const std::vector<ActuatorRequirement>& list, const std::string& at) {
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = at + "[" + std::to_string(i) + "]";
        if (!list[i].n_dof) {
          Fail(path, "a custom embodiment's actuator must declare n_dof", "nothing",
               "n_dof (custom rigs have no robot file to fill it from)");
        }
        if (!list[i].vla_action_key) {
          Fail(path, "a custom embodiment's actuator must declare vla_action_key", "nothing",
               "vla_action_key (custom rigs have no robot file to fill it from)");
        }
      }
    };
    need_explicit(m_.actuators_required, "actuators_required");
    if (!m_.embodiment_extra) return;
    need_explicit(m_.embodiment_extra->actuators, "embodiment_extra.actuators");
    // Every requirement must fit the surface the manifest itself declares for the rig.
    for (std::size_t i = 0; i < m_.actuators_required.size(); ++i) {
      const ActuatorRequirement& a = m_.actuators_required[i];
      const bool declared = std::any_of(
          m_.embodiment_extra->actuators.begin(), m_.embodiment_extra->actuators.end(),
          [&](const ActuatorRequirement& e) {
            return e.kind == a.kind && e.n_dof == a.n_dof && e.vla_action_key == a.vla_action_key;
          });
      if (!declared) {
        Fail("actuators_required[" + std::to_string(i) + "]",
             "not among the actuators embodiment_extra declares", Describe(a),
             "an entry of embodiment_extra.actuators with the same kind, n_dof and vla_action_key");
      }
    }
  }

  static std::string Describe(const ActuatorRequirement& a) {
    std::string text = "{kind: " + a.kind;
    if (a.n_dof) text += ", n_dof: " + std::to_string(*a.n_dof);
    if (a.vla_action_key) text += ", vla_action_key: " + *a.vla_action_key;
    return text + "}";
  }

  void CheckSemantics(const ActuatorRequirement& a, const std::string& path) {
    const ControlModeSemantics& s = a.control_mode_semantics;
    const std::string sp = path + ".control_mode_semantics";
    if (IsGripperMode(a.kind) && !s.gripper_convention) {
      Fail(sp, "kind '" + a.kind + "' requires control_mode_semantics.gripper_convention",
           "nothing", "one of " + JoinChoices(GripperConventions().values));
    }
    if (!IsGripperMode(a.kind) && s.gripper_convention) {
      Fail(sp + ".gripper_convention",
           "kind '" + a.kind + "' must not declare a gripper_convention; only gripper kinds do",
           *s.gripper_convention, "no gripper_convention");
    }
    if (IsCartesianMode(a.kind) && !s.reference_frame) {
      Fail(sp, "kind '" + a.kind + "' requires control_mode_semantics.reference_frame", "nothing",
           "the frame the cartesian command is expressed in");
    }
    if (!IsCartesianMode(a.kind) && s.reference_frame) {
      Fail(sp + ".reference_frame",
           "kind '" + a.kind + "' must not declare a reference_frame; only cartesian kinds do",
           *s.reference_frame, "no reference_frame");
    }
    if (s.joint_order && a.n_dof && static_cast<std::int64_t>(s.joint_order->size()) != *a.n_dof) {
      Fail(sp + ".joint_order", "joint_order length differs from n_dof",
           std::to_string(s.joint_order->size()) + " joints",
           std::to_string(*a.n_dof) + " (n_dof)");
    }
  }

  void Actuators() {
    for (std::size_t i = 0; i < m_.actuators_required.size(); ++i) {
      CheckSemantics(m_.actuators_required[i], "actuators_required[" + std::to_string(i) + "]");
    }
    if (m_.embodiment_extra) {
      for (std::size_t i = 0; i < m_.embodiment_extra->actuators.size(); ++i) {
        CheckSemantics(m_.embodiment_extra->actuators[i],
                       "embodiment_extra.actuators[" + std::to_string(i) + "]");
      }
    }
  }

  void RequireBlock(std::string_view key, const std::string& why) {
    if (!Present(key)) {
      Fail(std::string(key), "kind '" + m_.kind + "' requires " + std::string(key), "nothing", why);
    }
  }
  void ForbidBlocks(const std::vector<std::string>& keys) {
    for (const std::string& key : keys) {
      if (Present(key)) {
        Fail(key, "kind '" + m_.kind + "' must not declare " + key, {},
             "no " + key + " on a " + m_.kind + " skill");
      }
    }
  }
  void NoActuators(const std::string& why) {
    if (!m_.actuators_required.empty()) {
      Fail("actuators_required", "a " + m_.kind + " skill actuates nothing",
           std::to_string(m_.actuators_required.size()) + " entries", "no actuators_required", why);
    }
  }

  void KindRules() {
    const std::vector<std::string> kPolicyBlocks = {
        "processors", "state_contract", "action_contract", "n_action_steps", "starting_pose"};
    auto with = [](std::vector<std::string> a, std::vector<std::string> b) {
      a.insert(a.end(), b.begin(), b.end());
      return a;
    };
    if (Present("playbook") && m_.kind != "playbook" && !m_.kind.empty()) {
      Fail("playbook", "only playbook skills carry a playbook block", "kind " + m_.kind,
           "kind: playbook");
    }
    if (m_.reward_rskill_name && m_.kind != "vla" && !m_.kind.empty()) {
      Fail("reward_rskill_name", "only vla skills name a reward skill", "kind " + m_.kind,
           "kind: vla");
    }
    const auto at_least_one_actuator = [&] {
      if (m_.actuators_required.empty()) {
        Fail("actuators_required", "a " + m_.kind + " skill must declare at least one actuator",
             Present("actuators_required") ? "[]" : "nothing",
             "at least one {kind, control_mode_semantics} entry (ADR-0013 §4)",
             "e.g. actuators_required: [{kind: joint_position, control_mode_semantics: {mode: "
             "absolute}}]");
      }
    };
    if (m_.kind == "vla") {
      RequireBlock("model_family", "one of " + JoinChoices(ModelFamilies().values));
      RequireBlock("weights_uri", patterns::kWeightsUriText);
      at_least_one_actuator();
      ForbidBlocks({"ros_integration", "detector", "reward"});
    } else if (m_.kind == "ros_action" || m_.kind == "ros_service") {
      RequireBlock("ros_integration", "a ros_integration block");
      at_least_one_actuator();
      ForbidBlocks(
          with({"model_family", "weights_uri", "image_preprocessing", "detector", "reward"},
               kPolicyBlocks));
      if (m_.chunk_size != 1 && m_.chunk_size > 0) {
        Fail("chunk_size", "ROS skills execute one goal at a time", std::to_string(m_.chunk_size),
             "chunk_size=1");
      }
    } else if (m_.kind == "detector") {
      RequireBlock("detector", "a detector block");
      RequireBlock("weights_uri", patterns::kWeightsUriText);
      ForbidBlocks(with({"model_family", "ros_integration", "reward"}, kPolicyBlocks));
      NoActuators("A detector actuates nothing.");
    } else if (m_.kind == "vlm") {
      RequireBlock("weights_uri", patterns::kWeightsUriText);
      ForbidBlocks(
          with({"detector", "reward", "ros_integration", "image_preprocessing"}, kPolicyBlocks));
      NoActuators("A vlm actuates nothing.");
    } else if (m_.kind == "reward") {
      RequireBlock("reward", "a reward block");
      RequireBlock("weights_uri", patterns::kWeightsUriText);
      ForbidBlocks(with({"detector", "model_family", "ros_integration", "image_preprocessing"},
                        kPolicyBlocks));
      NoActuators("A reward model actuates nothing.");
    } else if (m_.kind == "playbook") {
      RequireBlock("playbook", "a playbook block");
      ForbidBlocks(with({"model_family", "weights_uri", "min_vram_gb", "detector", "reward",
                         "ros_integration", "image_preprocessing", "envelope"},
                        kPolicyBlocks));
      NoActuators("A playbook composes other skills and actuates nothing itself.");
      if (m_.role != "s2") Fail("role", "playbooks run at role s2", m_.role, "s2");
      if (std::find(m_.actions.begin(), m_.actions.end(), "plan") == m_.actions.end() &&
          !m_.actions.empty()) {
        Fail("actions", "playbooks must list the 'plan' action", {}, "'plan' among actions");
      }
      if (m_.chunk_size != 1 && m_.chunk_size > 0) {
        Fail("chunk_size", "playbooks run one step at a time", std::to_string(m_.chunk_size),
             "chunk_size=1");
      }
    }
  }

  void Weights() {
    if (!m_.weights_uri || m_.weights_uri->rfind("local://", 0) != 0) return;
    const std::filesystem::path relative = m_.weights_uri->substr(8);
    local_weights = (skill_dir_ / relative).lexically_normal();
    if (!mc_.require_local_weights) return;
    // The string stays inside (the pattern refuses `..` and absolute paths); the file it names
    // must too, with links followed.
    try {
      const ConfinedFolder folder(skill_dir_);
      std::error_code ec;
      if (std::filesystem::is_directory(local_weights, ec)) {
        folder.OpenDirectory(relative, false);
      } else {
        folder.Resolve(relative);
      }
    } catch (const InputError& e) {
      const Diagnostic& d = e.diagnostics().front();
      Fail("weights_uri", d.what == "no such file" ? "local weights not found" : d.what,
           "'" + *m_.weights_uri + "': " + d.got, d.expected);
    }
  }

  void Contracts() {
    if (m_.n_action_steps && m_.chunk_size > 0 && *m_.n_action_steps > m_.chunk_size) {
      Fail("n_action_steps", "n_action_steps exceeds chunk_size",
           std::to_string(*m_.n_action_steps),
           "at most chunk_size = " + std::to_string(m_.chunk_size));
    }
    if (m_.processors && m_.processors->preprocessor_uri == m_.processors->postprocessor_uri) {
      Fail("processors", "preprocessor_uri and postprocessor_uri must point to different files",
           "'" + m_.processors->preprocessor_uri + "' twice", "two different files");
    }
    if (m_.state_contract) StateContractRules(*m_.state_contract);
    if (m_.action_contract) ActionContractRules(*m_.action_contract);
    if (m_.starting_pose && m_.state_contract && m_.state_contract->dim &&
        static_cast<std::int64_t>(m_.starting_pose->size()) != *m_.state_contract->dim) {
      Fail("starting_pose", "starting_pose length differs from state_contract.dim",
           std::to_string(m_.starting_pose->size()) + " values",
           std::to_string(*m_.state_contract->dim));
    }
  }

  void StateContractRules(const StateContract& s) {
    const std::string layout = s.layout.value_or("");
    const bool wrapped = layout == "rc365" || layout == "human300_16d" || layout == "libero_eef8d";
    if (wrapped && !s.bindings) {
      Fail("state_contract", "layout '" + layout + "' requires bindings", "nothing",
           "state_contract.bindings");
    }
    if (!wrapped && s.bindings) {
      Fail("state_contract.bindings",
           layout.empty() ? "bindings need a wrapped layout"
                          : "layout '" + layout + "' takes no bindings",
           {}, "bindings only with layout rc365, human300_16d or libero_eef8d");
    }
    if (!s.bindings) return;
    if ((layout == "rc365" || layout == "human300_16d" || layout == "libero_eef8d") &&
        !s.bindings->eef_frame) {
      Fail("state_contract.bindings", "layout '" + layout + "' requires eef_frame", "nothing",
           "bindings.eef_frame");
    }
    if ((layout == "rc365" || layout == "human300_16d") && !s.bindings->base_frame) {
      Fail("state_contract.bindings", "layout '" + layout + "' requires base_frame", "nothing",
           "bindings.base_frame");
    }
    if (layout == "libero_eef8d" && s.bindings->gripper_qpos_joints.empty()) {
      Fail("state_contract.bindings", "layout 'libero_eef8d' requires gripper_qpos_joints", "[]",
           "at least one joint name");
    }
  }

  void ActionContractRules(const ActionContract& a) {
    // The total n_dof of the actuators, when every one declares it, is the action's width.
    const bool all_sized = !m_.actuators_required.empty() &&
                           std::all_of(m_.actuators_required.begin(), m_.actuators_required.end(),
                                       [](const ActuatorRequirement& r) { return r.n_dof; });
    if (all_sized) {
      std::int64_t total = 0;
      for (const auto& r : m_.actuators_required) total += *r.n_dof;
      if (total != a.dim) {
        Fail("action_contract.dim", "action_contract.dim differs from the actuators' total n_dof",
             std::to_string(a.dim), std::to_string(total) + " (sum of actuators_required n_dof)");
      }
    }
    if (!a.slots) return;
    if (a.slots->empty()) {
      Fail("action_contract.slots", "slots must not be empty", "[]",
           "at least one slot, or omit slots (slots must be omitted when not used)");
      return;
    }
    std::vector<int> cover(static_cast<std::size_t>(a.dim), 0);
    for (std::size_t i = 0; i < a.slots->size(); ++i) {
      const ActionSlot& s = (*a.slots)[i];
      const std::string path = "action_contract.slots[" + std::to_string(i) + "]";
      if (s.range.size() != 2) {
        Fail(path + ".range", "range must be [lo, hi]", std::to_string(s.range.size()) + " values",
             "two integers");
        continue;
      }
      const std::int64_t lo = s.range[0], hi = s.range[1];
      if (lo > hi) {
        Fail(path + ".range", "range lo > hi",
             "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]", "lo <= hi");
        continue;
      }
      if (hi >= a.dim) {
        Fail(path + ".range", "range reaches beyond dim", "hi " + std::to_string(hi),
             "hi < dim = " + std::to_string(a.dim));
        continue;
      }
      for (std::int64_t k = lo; k <= hi; ++k) ++cover[static_cast<std::size_t>(k)];
      SlotRules(s, path, hi - lo + 1);
    }
    for (std::int64_t k = 0; k < a.dim; ++k) {
      const int c = cover[static_cast<std::size_t>(k)];
      if (c == 0) {
        Fail("action_contract.slots", "index " + std::to_string(k) + " is not covered by any slot",
             {}, "every index of [0, dim) in exactly one slot");
      } else if (c > 1) {
        Fail("action_contract.slots",
             "index " + std::to_string(k) + " is covered by multiple slots",
             std::to_string(c) + " slots", "every index of [0, dim) in exactly one slot");
      }
    }
  }

  void SlotRules(const ActionSlot& s, const std::string& path, std::int64_t width) {
    if (s.discard) {
      if (s.control_mode || s.ee || s.frame || s.joint_names) {
        Fail(path, "a discard slot must set nothing else", {}, "only range and discard: true");
      }
      return;
    }
    if (!s.control_mode) {
      Fail(path, "slot needs a control_mode", "nothing", "a control mode, or discard: true");
      return;
    }
    const std::string& mode = *s.control_mode;
    auto forbid = [&](bool present, const char* field) {
      if (present) Fail(path + "." + field, "a " + mode + " slot must not set " + field);
    };
    auto need = [&](bool present, const char* field) {
      if (!present) Fail(path, "a " + mode + " slot requires " + field, "nothing", field);
    };
    if (IsJointMode(mode)) {
      forbid(s.ee.has_value(), "ee");
      forbid(s.frame.has_value(), "frame");
      if (s.joint_names && static_cast<std::int64_t>(s.joint_names->size()) != width) {
        Fail(path + ".joint_names", "joint_names length differs from the slot width",
             std::to_string(s.joint_names->size()), std::to_string(width));
      }
    } else if (IsCartesianMode(mode)) {
      need(s.ee.has_value(), "ee");
      need(s.frame.has_value(), "frame");
      forbid(s.joint_names.has_value(), "joint_names");
    } else if (mode == "body_twist") {
      need(s.frame.has_value(), "frame");
      forbid(s.ee.has_value(), "ee");
      forbid(s.joint_names.has_value(), "joint_names");
    } else if (IsGripperMode(mode)) {
      need(s.ee.has_value(), "ee");
      forbid(s.frame.has_value(), "frame");
      forbid(s.joint_names.has_value(), "joint_names");
    } else if (mode == "composite_mode") {
      if (width != 1)
        Fail(path + ".range", "a composite_mode slot is one wide", std::to_string(width), "1");
      forbid(s.ee.has_value(), "ee");
      forbid(s.frame.has_value(), "frame");
      forbid(s.joint_names.has_value(), "joint_names");
    }
  }

  void Blocks() {
    if (m_.ros_integration && m_.ros_integration->default_goal_json) {
      const auto parsed =
          nlohmann::json::parse(*m_.ros_integration->default_goal_json, nullptr, false);
      if (parsed.is_discarded()) {
        Fail("ros_integration.default_goal_json", "not valid JSON",
             *m_.ros_integration->default_goal_json, "a JSON object");
      } else if (!parsed.is_object()) {
        Fail("ros_integration.default_goal_json", "must be a JSON object",
             *m_.ros_integration->default_goal_json, "a JSON object");
      }
    }
    if (m_.reward) {
      const RewardContract& w = *m_.reward;
      if (w.progress_range && w.progress_range->size() == 2 &&
          !((*w.progress_range)[1] > (*w.progress_range)[0])) {
        Fail("reward.progress_range", "progress_range needs max > min", {}, "max > min");
      } else if (w.progress_range && w.progress_range->size() != 2) {
        Fail("reward.progress_range", "progress_range must be [min, max]",
             std::to_string(w.progress_range->size()) + " values", "two numbers");
      }
      if (w.check_floor && w.success_threshold && *w.check_floor > *w.success_threshold) {
        Fail("reward.check_floor", "check_floor exceeds success_threshold", {},
             "check_floor <= success_threshold");
      }
    }
    if (m_.capabilities_required.count("can_lift_kg")) {
      const auto& v = m_.capabilities_required.at("can_lift_kg");
      if (!v.is_number()) {
        Fail("capabilities_required.can_lift_kg", "can_lift_kg is a number", v.dump(), "a number");
      }
    }
  }

  Context& ctx_;
  ObjectReader& top_;
  const Manifest& m_;
  const ManifestContext& mc_;
  const std::filesystem::path& skill_dir_;
  const std::size_t field_errors_;  // diagnostics recorded before the cross-field pass
};

// rsim's suite ids first, then the external names kept for OpenRAL manifests that no suite runs.
std::vector<std::string> BenchmarkKeys(const std::set<std::string>& suite_ids) {
  std::vector<std::string> keys(suite_ids.begin(), suite_ids.end());
  for (const std::string& name : ExternalBenchmarkNames()) {
    // A reference suite carries an external name: list it once.
    if (!suite_ids.contains(name)) keys.push_back(name);
  }
  return keys;
}

}  // namespace

bool Manifest::is_commercial_use_allowed() const { return IsCommercialPosture(license); }

LoadedManifest ParseManifest(const YamlDocument& document, const ManifestContext& context) {
  LoadedManifest loaded;
  loaded.file = document.file;
  loaded.skill_dir = context.skill_dir.empty() ? std::filesystem::path(document.file).parent_path()
                                               : context.skill_dir;
  Context ctx(document.file);
  ObjectReader reader(ctx, document.root, "");
  ParseManifestFields(reader, loaded.manifest, BenchmarkKeys(context.suite_ids),
                      context.embodiments);
  reader.Finish();
  ctx.SortByPosition();  // field errors in file order; cross-field errors follow
  CrossChecks checks(ctx, reader, loaded.manifest, context, loaded.skill_dir);
  checks.Run();
  ctx.ThrowIfErrors();
  loaded.local_weights = checks.local_weights;
  return loaded;
}

LoadedManifest LoadManifest(const std::filesystem::path& file, const ManifestContext& context) {
  // The manifest is read as any file of its folder: a link that leads out of it is refused.
  const ConfinedFolder folder(file.parent_path());
  const YamlLimits limits;
  return ParseManifest(
      LoadYamlString(folder.Read(std::filesystem::absolute(file), limits.max_bytes), file.string()),
      context);
}

nlohmann::json ManifestJsonSchema(const std::set<std::string>& suite_ids,
                                  const std::vector<std::string>& embodiments) {
  Context ctx = Context::ForSchema();
  Manifest m;
  ObjectReader reader(ctx, YAML::Node(), "");
  ParseManifestFields(reader, m, BenchmarkKeys(suite_ids), embodiments);
  nlohmann::json schema = reader.TakeSchema();
  nlohmann::json out = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
                        {"$id", "https://rsim.dev/schema/rskill-manifest-0.1.json"},
                        {"title", "rSkill manifest (rsim, schema_version 0.1)"},
                        {"description",
                         "Field rules only; cross-field rules (per-kind blocks, custom "
                         "embodiments, slots) are enforced by rsim validate."}};
  out.update(schema);
  out["$defs"] = ctx.defs();
  return out;
}

nlohmann::json ExplainManifest(const LoadedManifest& loaded) {
  const Manifest& m = loaded.manifest;
  nlohmann::json sensors = nlohmann::json::array();
  for (const auto& s : m.sensors_required) {
    nlohmann::json j = {{"modality", s.modality}, {"count", s.count}};
    if (s.vla_feature_key) j["vla_feature_key"] = *s.vla_feature_key;
    if (s.min_width) j["min_width"] = *s.min_width;
    if (s.min_height) j["min_height"] = *s.min_height;
    sensors.push_back(j);
  }
  nlohmann::json actuators = nlohmann::json::array();
  for (const auto& a : m.actuators_required) {
    nlohmann::json j = {{"kind", a.kind}, {"mode", a.control_mode_semantics.mode}};
    j["n_dof"] = a.n_dof ? nlohmann::json(*a.n_dof) : nlohmann::json("from the robot's group");
    j["vla_action_key"] = a.vla_action_key ? nlohmann::json(*a.vla_action_key)
                                           : nlohmann::json("from the robot's group");
    if (a.control_mode_semantics.gripper_convention) {
      j["gripper_convention"] = *a.control_mode_semantics.gripper_convention;
    }
    if (a.control_mode_semantics.reference_frame) {
      j["reference_frame"] = *a.control_mode_semantics.reference_frame;
    }
    actuators.push_back(j);
  }
  nlohmann::json weights = nullptr;
  if (m.weights_uri) {
    weights = {{"uri", *m.weights_uri}};
    if (!loaded.local_weights.empty()) weights["local_path"] = loaded.local_weights.string();
  }
  return {{"file", loaded.file.string()},
          {"schema_version", m.schema_version},
          {"name", m.name},
          {"version", m.version},
          {"kind", m.kind},
          {"model_family", m.model_family ? nlohmann::json(*m.model_family) : nullptr},
          {"role", m.role},
          {"license", m.license},
          {"is_commercial_use_allowed", m.is_commercial_use_allowed()},
          {"embodiment_tags", m.embodiment_tags},
          {"sensors_required", sensors},
          {"actuators_required", actuators},
          {"runtime", m.runtime},
          {"quantization", {{"dtype", m.quantization.dtype}, {"backend", m.quantization.backend}}},
          {"weights", weights},
          {"chunk_size", m.chunk_size},
          {"n_action_steps", m.n_action_steps ? nlohmann::json(*m.n_action_steps) : nullptr},
          {"latency_budget_per_chunk_ms", m.latency_budget.per_chunk_ms},
          {"benchmarks", m.benchmarks},
          {"processors", m.processors ? "declared" : "not declared (optional, ADR-0013 §5)"}};
}

}  // namespace rsim::manifest
