#pragma once

// The closed sets of the rSkill format (OpenRAL V1 + ADR-0013), one function per set. Values are
// spelled exactly as in manifests; each set is listed once here and nowhere else.

#include <string>
#include <string_view>
#include <vector>

#include "manifest/field_reader.h"

namespace rsim::manifest {

// Manifest embodiment tags rsim accepts: `embodiments` (the canonical ones: those the binary
// registers, embodiments/registry.h) plus `custom` and `any`. OpenRAL's other tags
// (so101_follower, g1, ...) are refused with a hint.
EnumSet EmbodimentTags(const std::vector<std::string>& embodiments);

const EnumSet& ControlModes();
const EnumSet& SkillKinds();
const EnumSet& ModelFamilies();
const EnumSet& LicensePostures();
const EnumSet& Roles();
const EnumSet& Runtimes();
const EnumSet& QuantizationDtypes();
const EnumSet& QuantizationBackends();
const EnumSet& SensorModalities();
const EnumSet& SkillActions();
const EnumSet& GripperConventions();
const EnumSet& ControlModeKinds();  // absolute | delta
const EnumSet& ActionRepresentations();
const EnumSet& StateLayouts();
const EnumSet& QuaternionConventions();
const EnumSet& CapabilityFlags();  // keys of capabilities_required
const EnumSet& EmbodimentKinds();
const EnumSet& JointTypes();
const EnumSet& JointRoles();
const EnumSet& GoalBuilders();

// OpenRAL's benchmark names, accepted as `benchmarks` keys and kept as they are. rsim never
// writes them and its own suite ids must not collide with them.
const std::vector<std::string>& ExternalBenchmarkNames();

bool IsGripperMode(std::string_view mode);
bool IsCartesianMode(std::string_view mode);
bool IsJointMode(std::string_view mode);
// Kinds whose skills emit actions (and so must declare actuators_required).
bool IsActuatingKind(std::string_view kind);
// License postures under which the weights may be used commercially.
bool IsCommercialPosture(std::string_view license);

}  // namespace rsim::manifest
