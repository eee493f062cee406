// Manifest parse + validate (rskills/act-aloha/rskill.yaml) and the compatibility check of
// act-aloha against rsim's ALOHA scene.

#include <benchmark/benchmark.h>

#include <filesystem>

#include "embodiments/registry.h"
#include "manifest/compatibility.h"
#include "manifest/manifest.h"
#include "manifest/robot_description.h"
#include "manifest/suite.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim {
namespace {

const std::filesystem::path kRoot = RSIM_SOURCE_DIR;

manifest::ManifestContext Context() {
  manifest::ManifestContext context;
  context.suite_ids = manifest::SuiteIds(kRoot / "eval/suites");
  context.embodiments = embodiments::Builtin().names();
  return context;
}

void BM_LoadManifestActAloha(benchmark::State& state) {
  const manifest::ManifestContext context = Context();
  const std::filesystem::path file = kRoot / "rskills/act-aloha/rskill.yaml";
  for (auto _ : state) {
    const manifest::LoadedManifest loaded = manifest::LoadManifest(file, context);
    benchmark::DoNotOptimize(loaded.manifest.chunk_size);
  }
}
BENCHMARK(BM_LoadManifestActAloha)->Unit(benchmark::kMicrosecond);

void BM_CheckCompatibilityActAlohaOnAloha(benchmark::State& state) {
  const manifest::LoadedManifest skill =
      manifest::LoadManifest(kRoot / "rskills/act-aloha/rskill.yaml", Context());
  const sim::TaskSpec spec = sim::LoadTaskSpec(kRoot / "embodiments/aloha/transfer_cube/task.yaml");
  const manifest::LoadedRobot robot = manifest::LoadRobot(spec.robot_file);
  const sim::ModelPtr model = sim::LoadModel(spec.scene_xml);
  const manifest::SceneSurface surface = sim::ExtractSurface(*model, spec.scene_xml.string());
  for (auto _ : state) {
    const manifest::CompatibilityReport report =
        manifest::CheckCompatibility(skill.manifest, robot.robot, surface);
    if (!report.ok()) state.SkipWithError("act-aloha does not fit aloha");
    benchmark::DoNotOptimize(report.checks.size());
  }
}
BENCHMARK(BM_CheckCompatibilityActAlohaOnAloha)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rsim

BENCHMARK_MAIN();
