#pragma once

// The rSkill manifest (`rskill.yaml`, schema_version "0.1"): OpenRAL's V1 field surface with
// ADR-0013's actuators_required and `custom` embodiment hatch, validated strictly.
// Field meanings follow ../shared/reference/rskill-schema.md §3-§6; where rsim is stricter than
// the reference, the comment on the field says so.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "manifest/yaml_document.h"

namespace rsim::manifest {

struct SensorRequirement {
  std::string modality;
  std::optional<std::string> vla_feature_key;
  std::optional<std::int64_t> min_width;
  std::optional<std::int64_t> min_height;
  std::int64_t count = 1;  // ignored when keyed
};

struct ControlModeSemantics {
  std::string mode;                               // absolute | delta
  std::optional<std::string> gripper_convention;  // required for gripper kinds only
  std::optional<std::vector<std::string>> joint_order;
  std::optional<std::string> reference_frame;  // required for cartesian kinds only
};

// ADR-0013: what a skill drives. n_dof and vla_action_key are filled from the robot's action
// group for canonical embodiments and must be given for `custom` ones.
struct ActuatorRequirement {
  std::string kind;  // a ControlMode
  std::optional<std::int64_t> n_dof;
  std::optional<std::string> vla_action_key;
  ControlModeSemantics control_mode_semantics;
};

struct EmbodimentExtra {
  std::vector<SensorRequirement> sensors;
  std::vector<ActuatorRequirement> actuators;
};

// policy_extras.server: the skill's own policy is served over openpi's WebSocket protocol
// (docs/remote_policies.md).
struct PolicyServer {
  std::string url;                     // ws://HOST:PORT[/PATH]
  std::optional<std::string> mapping;  // a name in policies::RemoteMappings(), checked at open
};

struct LatencyBudget {
  double per_chunk_ms = 0;
  std::optional<double> warmup_ms;
  std::optional<double> load_ms;
  std::optional<double> max_execution_s;
};

struct QuantizationConfig {
  std::string dtype = "fp32";
  std::string backend = "pytorch";
  bool per_channel = false;
  std::optional<std::string> calibration_dataset;
  nlohmann::json extra = nlohmann::json::object();
};

struct Processors {
  std::string preprocessor_uri;
  std::string postprocessor_uri;
};

struct ImagePreprocessing {
  bool flip_180 = false;
  bool flip_vertical = false;
  std::string input_template = "observation.images.{cam}";
  std::map<std::string, std::string> aliases;
  std::optional<std::string> norm_tag;
  std::optional<std::int64_t> image_max_crops;
};

struct StateContractBindings {
  std::optional<std::string> eef_frame;
  std::optional<std::string> base_frame;
  std::string world_frame = "map";
  std::vector<std::string> gripper_qpos_joints;
  std::string quaternion_convention = "xyzw";
};

struct StateContract {
  std::optional<std::string> layout;
  std::optional<std::int64_t> dim;
  std::optional<StateContractBindings> bindings;
};

struct ActionSlot {
  std::vector<std::int64_t> range;  // [lo, hi], inclusive
  std::optional<std::string> control_mode;
  bool discard = false;
  std::optional<std::string> ee;
  std::optional<std::string> frame;
  std::optional<std::vector<std::string>> joint_names;
};

struct ActionContract {
  std::int64_t dim = 0;
  std::optional<std::string> representation;
  std::optional<std::vector<ActionSlot>> slots;
};

struct RosIntegration {
  std::string package;
  std::string interface_type;
  std::string interface_name;
  std::optional<std::string> default_goal_json;
  std::optional<std::string> result_trajectory_field;
  std::vector<std::string> ros_dependencies;
  std::optional<std::string> goal_builder;
};

struct DetectorContract {
  std::vector<std::string> labels;
  std::optional<std::int64_t> input_size;
  std::optional<double> score_threshold;
  std::optional<std::string> engine;
  std::optional<std::string> mode;
  std::optional<std::int64_t> max_side;
};

struct RewardContract {
  std::optional<double> frame_window_s;
  std::optional<double> target_fps;
  std::optional<std::vector<double>> progress_range;  // [min, max]
  std::optional<double> check_floor;
  std::optional<double> success_threshold;
  std::optional<std::int64_t> num_bins;
};

struct PlaybookContract {
  std::string trigger;
  std::string body_uri;
  std::vector<std::string> composes_tools;
  std::string done_predicate;
  std::int64_t max_steps = 0;
};

struct Manifest {
  std::string schema_version = "0.1";
  std::string name;
  std::string version;
  std::string license = "unknown";
  std::string role = "s1";
  std::string kind;
  std::optional<std::string> model_family;
  std::vector<std::string> embodiment_tags;
  std::optional<EmbodimentExtra> embodiment_extra;
  std::map<std::string, nlohmann::json> capabilities_required;
  std::vector<SensorRequirement> sensors_required;
  std::vector<ActuatorRequirement> actuators_required;
  std::string runtime = "pytorch";
  QuantizationConfig quantization;
  std::optional<std::string> weights_uri;
  std::int64_t chunk_size = 0;
  LatencyBudget latency_budget;
  std::optional<std::map<std::string, double>> min_vram_gb;
  std::optional<std::string> fallback_skill_id;
  std::map<std::string, double> benchmarks;
  std::vector<std::string> evaluated_tasks;
  std::optional<std::string> sim_env_control_mode;
  nlohmann::json policy_extras = nlohmann::json::object();
  std::optional<PolicyServer> policy_server;  // policy_extras.server, checked at load
  std::optional<std::string> paper_url;
  std::optional<std::string> dataset_uri;
  std::optional<std::string> source_repo;
  std::string description;
  std::vector<std::string> actions;
  std::vector<std::string> objects;
  std::vector<std::string> scenes;
  std::optional<nlohmann::json> envelope;
  std::optional<Processors> processors;
  std::optional<ImagePreprocessing> image_preprocessing;
  std::optional<StateContract> state_contract;
  std::optional<ActionContract> action_contract;
  std::optional<std::int64_t> n_action_steps;
  std::optional<std::vector<double>> starting_pose;
  std::optional<RosIntegration> ros_integration;
  std::optional<DetectorContract> detector;
  std::optional<RewardContract> reward;
  std::optional<PlaybookContract> playbook;
  std::optional<std::string> reward_rskill_name;
  std::optional<nlohmann::json> goal_params_schema;

  // Derived (reference: is_commercial_use_allowed).
  bool is_commercial_use_allowed() const;
};

// What validation needs from outside the file.
struct ManifestContext {
  // rsim's suite ids (the stems of eval/suites/*.yaml): with ExternalBenchmarkNames(), the only
  // accepted `benchmarks` keys.
  std::set<std::string> suite_ids;
  // The canonical embodiment tags: the embodiments the binary registers (embodiments/registry.h).
  std::vector<std::string> embodiments;
  // The skill folder `local://` paths resolve against; empty: the manifest file's folder.
  std::filesystem::path skill_dir;
  // Check that a local:// weights path exists (off for inline test fixtures).
  bool require_local_weights = true;
};

// A manifest with where it came from.
struct LoadedManifest {
  Manifest manifest;
  std::filesystem::path file;
  std::filesystem::path skill_dir;
  // weights_uri resolved: an absolute path for local://, empty for hf:// or none.
  std::filesystem::path local_weights;
};

// Parses and validates. Throws rsim::InputError listing every field error of the document, then
// every cross-field error, each as FILE:LINE:COL: error: PATH: WHAT; got X; expected Y.
LoadedManifest LoadManifest(const std::filesystem::path& file, const ManifestContext& context);
LoadedManifest ParseManifest(const YamlDocument& document, const ManifestContext& context);

// The manifest's JSON Schema (draft 2020-12) for a repository whose suites are `suite_ids`
// (they are the closed set of `benchmarks` keys) and whose canonical embodiments are
// `embodiments`. It encodes field rules, not cross-field ones.
nlohmann::json ManifestJsonSchema(const std::set<std::string>& suite_ids,
                                  const std::vector<std::string>& embodiments);

// A normalised view of the manifest (defaults filled, derived fields added), for `rsim validate
// --explain`.
nlohmann::json ExplainManifest(const LoadedManifest& loaded);

}  // namespace rsim::manifest
