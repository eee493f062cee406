// insertion's expert on gym-aloha's scene: the same plan through the fingertip sites gym-aloha's
// grippers carry (see transfer_cube_gym_aloha_expert.cc), grasps high enough that the fingertips,
// 2.5 cm below the grasp point when pointing down, clear the table, and gym-aloha's socket: 6 cm
// from its centre to the mouth and the pin's tip 2 cm inside.

#include "embodiments/aloha/insertion_expert.h"

namespace rsim::embodiments::aloha::insertion_gym_aloha {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  const sim::TaskSpec& task = context.task;
  const double peg_half_length = task.ObjectNumber("/peg/size_m/0") / 2;
  const double mouth = task.ObjectNumber("/socket/size_m/0") / 2;
  const double pin_tip = task.ObjectNumber("/socket/pin_length_m") / 2;
  return MakeInsertionExpert(context, {.expert_name = "scripted_insertion_gym_aloha",
                                       .sites = {"cali_left_site1", "cali_right_site1", 0.025},
                                       .peg_grasp = {0.03, 0, 0.02},
                                       .socket_grasp = {0, 0, 0.01},
                                       .axis_offset = mouth + peg_half_length,
                                       .final_depth = mouth - pin_tip + 0.005,
                                       .rest_z = InsertionLayout::RestHeights{
                                           .peg = task.ObjectNumber("/peg/size_m/2") / 2,
                                           .socket = task.ObjectNumber("/socket/size_m/2") / 2}});
}

}  // namespace rsim::embodiments::aloha::insertion_gym_aloha
