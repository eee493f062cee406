// `rsim policy inspect|run|conformance` as users run them (through RunCli).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "eval/cli.h"
#include "nn/npy.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

struct CliRun {
  int code;
  std::string out;
  std::string err;
};

CliRun Rsim(std::vector<std::string> args) {
  args.insert(args.begin(), "rsim");
  std::ostringstream out, err;
  const int code = RunCli(args, out, err);
  return {code, out.str(), err.str()};
}

const std::filesystem::path kData = std::filesystem::path(RSIM_TESTDATA_DIR) / "nn";

TEST(PolicyCommandTest, InspectPrintsTheModel) {
  const CliRun run = Rsim({"policy", "inspect", (kData / "mlp.onnx").string()});
  EXPECT_EQ(run.code, kExitOk) << run.err;
  EXPECT_THAT(run.out,
              AllOf(HasSubstr("ir_version 8, opset 17"), HasSubstr("producer  pytorch"),
                    HasSubstr("obs  float32[batch, 10]"), HasSubstr("action  float32[batch, 7]"),
                    HasSubstr("rsim.test_model: mlp"), HasSubstr("Gemm"),
                    HasSubstr("runtime   supported")));
}

TEST(PolicyCommandTest, InspectNamesUnsupportedOpsAndExitsThree) {
  const CliRun run = Rsim({"policy", "inspect", (kData / "unsupported_ops.onnx").string()});
  EXPECT_EQ(run.code, kExitMismatch);
  EXPECT_THAT(run.out, HasSubstr("NOT supported: 3 problems"));
  EXPECT_THAT(run.err, AllOf(HasSubstr("node 'det_node': unsupported op Det-11"),
                             HasSubstr("node 'nonzero_node'"), HasSubstr("node 'custom_node'")));
}

TEST(PolicyCommandTest, InspectRefusesABadFileWithExitTwo) {
  const std::string bad = (kData / "mlp_b1_input.npy").string();
  const CliRun run = Rsim({"policy", "inspect", bad});
  EXPECT_EQ(run.code, kExitBadInput);
  EXPECT_THAT(run.err, HasSubstr(bad + ": error: not an ONNX model"));
  EXPECT_EQ(Rsim({"policy", "inspect", "/nonexistent.onnx"}).code, kExitBadInput);
}

TEST(PolicyCommandTest, RunWritesOutputsThatMatchPyTorch) {
  const std::filesystem::path out =
      std::filesystem::path(rsim::testing::UniqueTempPath("rsim_policy_run").string() + ".npy");
  const CliRun run =
      Rsim({"policy", "run", (kData / "mlp.onnx").string(), "--input",
            "obs=" + (kData / "mlp_b3_input.npy").string(), "--output", "action=" + out.string()});
  ASSERT_EQ(run.code, kExitOk) << run.err;
  EXPECT_THAT(run.out, HasSubstr("action  float32[3, 7]  -> "));
  const nn::Tensor got = nn::ReadNpy(out);
  const nn::Tensor want = nn::ReadNpy(kData / "mlp_b3_output.npy");
  ASSERT_EQ(got.shape(), want.shape());
  for (std::int64_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got.data<float>()[i], want.data<float>()[i], 1e-5);
  }
  std::filesystem::remove(out);
}

TEST(PolicyCommandTest, RunChecksNamesAndShapes) {
  const std::string model = (kData / "mlp.onnx").string();
  const CliRun unknown =
      Rsim({"policy", "run", model, "--input", "state=" + (kData / "mlp_b1_input.npy").string()});
  EXPECT_EQ(unknown.code, kExitBadInput);
  EXPECT_THAT(unknown.err, HasSubstr("the model has no input named 'state'; expected one of: obs"));
  const CliRun shape =
      Rsim({"policy", "run", model, "--input", (kData / "transformer_b1_input.npy").string()});
  EXPECT_EQ(shape.code, kExitBadInput);
  EXPECT_THAT(shape.err, HasSubstr("input 'obs': error: wrong rank"));
  const CliRun output = Rsim({"policy", "run", model, "--input",
                              (kData / "mlp_b1_input.npy").string(), "--output", "nope=x.npy"});
  EXPECT_EQ(output.code, kExitBadInput);
  EXPECT_THAT(output.err,
              HasSubstr("the model has no output named 'nope'; expected one of: action"));
  const CliRun timed = Rsim({"policy", "run", (kData / "transformer.onnx").string(), "--input",
                             (kData / "transformer_b1_input.npy").string(), "--repeat", "20"});
  EXPECT_EQ(timed.code, kExitOk) << timed.err;
  EXPECT_THAT(timed.out, AllOf(HasSubstr("latency   median"), HasSubstr("y  float32[1, 8, 32]")));
  // and the peak resident memory before loading, loaded and after the calls, never falling
  const std::string marker = "memory    peak resident ";
  const std::size_t at = timed.out.find(marker);
  ASSERT_NE(at, std::string::npos) << timed.out;
  std::istringstream line(timed.out.substr(at + marker.size()));
  double before = 0, loaded = 0, after = 0;
  std::string unit, w1, w2, w3, w4;
  line >> before >> unit >> w1 >> w2 >> loaded >> unit >> w3 >> after >> unit >> w4;
  EXPECT_EQ(w1 + " " + w2 + " " + w3 + " " + w4, "before loading, loaded, after");
  EXPECT_GT(before, 1.0);
  EXPECT_LE(before, loaded);
  EXPECT_LE(loaded, after);
}

TEST(PolicyCommandTest, ProfileListsOpTypesAndTheSlowestNodes) {
  const CliRun profiled =
      Rsim({"policy", "run", (kData / "transformer.onnx").string(), "--input",
            (kData / "transformer_b1_input.npy").string(), "--repeat", "5", "--profile"});
  EXPECT_EQ(profiled.code, kExitOk) << profiled.err;
  EXPECT_THAT(profiled.out, AllOf(HasSubstr("profile   mean ms per call by op over 4 calls"),
                                  HasSubstr("  MatMul "), HasSubstr("  slowest nodes:"),
                                  HasSubstr("latency   median")));
}

}  // namespace
}  // namespace rsim::eval
