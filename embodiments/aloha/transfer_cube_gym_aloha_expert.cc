// transfer_cube's expert on gym-aloha's scene: the same plan, aimed through the fingertip sites
// gym-aloha's grippers carry (cali_<side>_site1, 0.15 m out along the gripper; the finger pads
// span 0.064-0.154 m, so the grasp point is 2.5 cm behind the site), for its box as it lands.

#include "embodiments/aloha/transfer_cube_expert.h"

namespace rsim::embodiments::aloha::transfer_cube_gym_aloha {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return MakeTransferCubeExpert(context,
                                {.expert_name = "scripted_transfer_cube_gym_aloha",
                                 .sites = {"cali_left_site1", "cali_right_site1", 0.025},
                                 .cube_body = "box",
                                 .cube_rest_z = context.task.ObjectNumber("/box/size_m/2") / 2});
}

}  // namespace rsim::embodiments::aloha::transfer_cube_gym_aloha
