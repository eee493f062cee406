#pragma once

// ALOHA transfer-cube's expert on any bimanual ViperX scene that names its grippers' sites and the
// cube's body: rsim's own scene (transfer_cube) and gym-aloha's (transfer_cube_gym_aloha).

#include <memory>
#include <optional>
#include <string>

#include "embodiments/aloha/bimanual_expert.h"

namespace rsim::embodiments::aloha {

struct TransferCubeLayout {
  std::string expert_name;  // scripted_<task>
  GripperSites sites;
  std::string cube_body;
  // gym-aloha draws the box's centre 5 cm up and lets it fall onto the table: plan for where it
  // comes to rest (its centre this high), not for where the first step sees it.
  std::optional<double> cube_rest_z;
};

// Throws rsim::Error naming the expert when the scene lacks a named body or site.
std::unique_ptr<policies::Policy> MakeTransferCubeExpert(const policies::PolicyContext& context,
                                                         const TransferCubeLayout& layout);

}  // namespace rsim::embodiments::aloha
