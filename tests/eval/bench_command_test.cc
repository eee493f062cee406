#include "eval/bench_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "eval/bench_peers.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

TEST(HostNoiseTest, SpreadIsTheRangeOverTheMedian) {
  EXPECT_DOUBLE_EQ(RelativeSpread({100, 110, 90, 105, 95}), 0.2);
  EXPECT_DOUBLE_EQ(RelativeSpread({5, 5, 5}), 0.0);
  EXPECT_DOUBLE_EQ(RelativeSpread({7}), 0.0);
  EXPECT_DOUBLE_EQ(RelativeSpread({}), 0.0);
  EXPECT_DOUBLE_EQ(RelativeSpread({0, 0, 0}), 0.0);
}

// The bare loops' repeats of two full runs on one 2-vCPU VM: results/perf/2026-12-13.json (7f1a740,
// quiet) and a run at e43c351 next to a busy neighbour, whose rollout ratio read 0.945 and scaling
// 1.07 x bare, both noise.
TEST(HostNoiseTest, ABusyHostIsTold) {
  const std::vector<double> quiet_1 = {62333, 63921, 54760, 57004, 61684, 61328,
                                       58823, 57841, 57429, 63321, 59565};
  const std::vector<double> quiet_2 = {119128, 115581, 107871, 111192, 117673, 117444,
                                       125305, 119353, 122121, 101547, 122121};
  const std::vector<double> busy_1 = {42360, 57812, 42898, 41714, 39318, 44504,
                                      39402, 52076, 47289, 40437, 47665};
  const std::vector<double> render = {8.5,  8.33, 7.64, 7.63, 7.61, 8.03,
                                      7.76, 7.5,  7.82, 8.17, 7.64};
  const HostNoise quiet = MeasureHostNoise(quiet_1, quiet_2, render);
  EXPECT_LT(quiet.bare_1_thread, kBusyHostSpread);
  EXPECT_FALSE(HostWasBusy(quiet));
  const HostNoise busy = MeasureHostNoise(busy_1, quiet_2, render);
  EXPECT_GT(busy.bare_1_thread, kBusyHostSpread);
  EXPECT_TRUE(HostWasBusy(busy));
  EXPECT_TRUE(HostWasBusy(MeasureHostNoise(quiet_1, busy_1, render)));  // either loop
  // a render loop's spread is reported, not judged: the render ratio pairs frames closely
  EXPECT_FALSE(HostWasBusy(MeasureHostNoise(quiet_1, quiet_2, {5, 10, 7})));
}

// The executor benchmark's model set (tests/benchmark/make_models.py): a checkout without it is
// told how to make it and measures nothing; a models.json that is not a set is refused with
// what was expected; a model whose file is missing is reported as not measured.
TEST(OnnxModelSetTest, AbsentMalformedAndMissingModels) {
  namespace fs = std::filesystem;
  const fs::path root = rsim::testing::UniqueTempPath("rsim_bench_model_set");
  fs::create_directories(root / bench::kBenchmarkModelsDir);
  Workspace ws;
  ws.root = root;
  const bench::Sizes sizes = bench::SizesFor(true);
  std::ostringstream out;
  fs::remove(root / bench::kBenchmarkModelsDir / "models.json");
  EXPECT_TRUE(bench::CompareOnnxModelSet(ws, "", sizes, out).empty());
  EXPECT_THAT(out.str(), ::testing::HasSubstr("tests/benchmark/make_models.py makes it"));

  std::ofstream(root / bench::kBenchmarkModelsDir / "models.json") << "{\"model\": []}";
  try {
    bench::CompareOnnxModelSet(ws, "", sizes, out);
    ADD_FAILURE() << "a models.json without \"models\" was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::AllOf(::testing::HasSubstr("models.json: not a model set"),
                                           ::testing::HasSubstr("expected {\"models\": [...]}")));
  }

  std::ofstream(root / bench::kBenchmarkModelsDir / "models.json")
      << R"({"models": [{"name": "gone", "model": "gone/model.onnx", "inputs": {}, "calls": 5}]})";
  const auto results = bench::CompareOnnxModelSet(ws, "", sizes, out);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].first, "gone");
  EXPECT_TRUE(results[0].second.ratio.is_null());
  EXPECT_THAT(results[0].second.note,
              ::testing::AllOf(::testing::HasSubstr("gone/model.onnx does not exist"),
                               ::testing::HasSubstr("not measured")));
  fs::remove_all(root);
}

}  // namespace
}  // namespace rsim::eval
