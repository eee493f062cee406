#include "core/numpy_random.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rsim {
namespace {

// The fixture holds NumPy's and gym-aloha's own numbers as float.hex() strings
// (scripts/peers/make_gym_aloha_fixtures.py); strtod reads them back exactly.
double FromHex(const nlohmann::json& value) {
  return std::strtod(value.get<std::string>().c_str(), nullptr);
}

nlohmann::json Fixture() {
  std::ifstream in(std::string(RSIM_TESTDATA_DIR) + "/gym_aloha/initial_poses.json");
  return nlohmann::json::parse(in);
}

// The reference's MT19937 test vector: init_genrand(5489)'s first output is 3499211612.
TEST(NumpyRandomStateTest, IsMt19937SeededByInitGenrand) {
  NumpyRandomState state(5489);
  EXPECT_EQ(state.NextUint32(), 3499211612U);
}

TEST(NumpyRandomStateTest, RandomSampleEqualsNumpysToTheBit) {
  const nlohmann::json fixture = Fixture();
  ASSERT_GE(fixture["seeds"].size(), 50U);
  for (const auto& row : fixture["seeds"]) {
    NumpyRandomState state(row["seed"].get<std::uint32_t>());
    for (const auto& expected : row["random_sample"]) {
      EXPECT_EQ(state.RandomSample(), FromHex(expected)) << "seed " << row["seed"];
    }
  }
}

// gym-aloha's sample_box_pose and sample_insertion_pose (peg first, then socket from the same
// generator), reproduced with Uniform over their ranges.
TEST(NumpyRandomStateTest, UniformReproducesGymAlohasInitialPoses) {
  const nlohmann::json fixture = Fixture();
  for (const auto& row : fixture["seeds"]) {
    const auto seed = row["seed"].get<std::uint32_t>();
    NumpyRandomState box(seed);
    const std::vector<double> cube = {box.Uniform(0.0, 0.2), box.Uniform(0.4, 0.6),
                                      box.Uniform(0.05, 0.05)};
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(cube[i], FromHex(row["box_position"][i])) << "seed " << seed << " axis " << i;
    }
    NumpyRandomState insertion(seed);
    const std::vector<double> peg = {insertion.Uniform(0.1, 0.2), insertion.Uniform(0.4, 0.6),
                                     insertion.Uniform(0.05, 0.05)};
    const std::vector<double> socket = {insertion.Uniform(-0.2, -0.1), insertion.Uniform(0.4, 0.6),
                                        insertion.Uniform(0.05, 0.05)};
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(peg[i], FromHex(row["peg_position"][i])) << "seed " << seed << " axis " << i;
      EXPECT_EQ(socket[i], FromHex(row["socket_position"][i])) << "seed " << seed << " axis " << i;
    }
  }
}

}  // namespace
}  // namespace rsim
