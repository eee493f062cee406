// rsim's expert for Meta-World's peg-insert-side-v3: metaworld_expert.h.

#include "embodiments/sawyer/metaworld_expert.h"

namespace rsim::embodiments::sawyer::peg_insert_side_metaworld {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return metaworld::MakeExpert(context, "scripted_peg_insert_side_metaworld",
                               metaworld::PegInsertSideStrategy, metaworld::Env::kPegInsertSide);
}

}  // namespace rsim::embodiments::sawyer::peg_insert_side_metaworld
