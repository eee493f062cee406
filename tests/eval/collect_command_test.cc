// rsim collect: a dataset of expert episodes rendered as the suite it is for renders (size,
// shadows, MSAA), described in dataset.json; bad input refused before anything is written.

#include "eval/collect_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "eval/cli.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class CollectTest : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove_all(out_); }
  CollectOptions Options() const {
    CollectOptions o;
    o.skill = "act-aloha";
    o.episodes = 2;
    o.seed = 7;
    o.width = 128;
    o.height = 96;
    o.max_steps = 3;
    o.out = out_.string();
    return o;
  }
  int Run(const CollectOptions& o) {
    out_text_.str("");
    err_text_.str("");
    return CollectCommand(Workspace{RSIM_SOURCE_DIR}, o, out_text_, err_text_);
  }
  const fs::path out_ = rsim::testing::UniqueTempPath("rsim_collect_test");
  std::ostringstream out_text_, err_text_;
};

TEST_F(CollectTest, WritesTheEpisodesRenderedAsTheSuiteRenders) {
  CollectOptions o = Options();
  o.task = "transfer_cube_gym_aloha";
  o.shadows = true;
  o.msaa_samples = 4;
  ASSERT_EQ(Run(o), kExitOk) << err_text_.str();
  const nlohmann::json dataset = nlohmann::json::parse(std::ifstream(out_ / "dataset.json"));
  EXPECT_EQ(dataset["task"], "transfer_cube_gym_aloha");
  EXPECT_EQ(dataset["policy"], "scripted_transfer_cube_gym_aloha");
  EXPECT_EQ(dataset["image_size"], nlohmann::json({96, 128}));
  EXPECT_EQ(dataset["render"], nlohmann::json({{"shadows", true}, {"msaa_samples", 4}}));
  ASSERT_EQ(dataset["episodes"].size(), 2u);
  for (const auto& episode : dataset["episodes"]) {
    EXPECT_TRUE(fs::is_regular_file(out_ / episode["file"].get<std::string>())) << episode;
  }
}

TEST_F(CollectTest, RefusesNoEpisodesAndAFolderThatHoldsADataset) {
  CollectOptions o = Options();
  o.episodes = 0;
  EXPECT_EQ(Run(o), kExitBadInput);
  EXPECT_THAT(err_text_.str(), HasSubstr("--episodes must be at least 1; got 0"));
  EXPECT_FALSE(fs::exists(out_));
  o = Options();
  o.episodes = 1;
  ASSERT_EQ(Run(o), kExitOk) << err_text_.str();
  EXPECT_EQ(Run(o), kExitBadInput);
  EXPECT_THAT(err_text_.str(), HasSubstr("already holds a dataset (dataset.json)"));
}

}  // namespace
}  // namespace rsim::eval
