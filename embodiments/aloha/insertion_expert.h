#pragma once

// ALOHA insertion's expert on any bimanual ViperX scene with bodies `peg` and `socket`, the socket
// open towards +x: rsim's own scene (insertion) and gym-aloha's (insertion_gym_aloha). Their
// sockets differ in length and in where the pin starts, so the layout carries the depths.

#include <memory>
#include <optional>
#include <string>

#include "embodiments/aloha/bimanual_expert.h"

namespace rsim::embodiments::aloha {

struct InsertionLayout {
  std::string expert_name;  // scripted_<task>
  GripperSites sites;
  Vec3 peg_grasp;     // the right grasp point vs the peg's centre
  Vec3 socket_grasp;  // the left grasp point vs the socket's centre
  // The peg's centre on the socket axis at (axis_offset - depth) from the socket's centre:
  // axis_offset is the distance to the mouth plus the peg's half-length, so depth 0 puts the
  // peg's tip at the mouth. The right arm presses to final_depth, a few mm past the pin's tip.
  double axis_offset = 0;
  double final_depth = 0;
  // gym-aloha draws both objects' centres 5 cm up and lets them fall: plan for where they rest.
  struct RestHeights {
    double peg = 0, socket = 0;
  };
  std::optional<RestHeights> rest_z;
};

// Throws rsim::Error naming the expert when the scene lacks a named body or site.
std::unique_ptr<policies::Policy> MakeInsertionExpert(const policies::PolicyContext& context,
                                                      const InsertionLayout& layout);

}  // namespace rsim::embodiments::aloha
