#pragma once

// Benchmark suites: one file per suite, eval/suites/<id>.yaml. The set of suite files is rsim's
// closed set of `benchmarks` keys. Suite ids start with "rsim_" so they can never be mistaken for
// an external benchmark's score (a score on rsim's scene is not a gym-aloha score). The one
// exception is a suite with a `reference` block: it runs another project's benchmark on that
// project's own scenes, held equal to it by a parity test, and so carries the benchmark's own name
// (aloha_transfer_cube).

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "manifest/yaml_document.h"

namespace rsim::manifest {

struct RenderSettings {
  std::int64_t width = 640;
  std::int64_t height = 480;
  bool shadows = false;
  std::int64_t msaa_samples = 0;  // offscreen multisampling; 0 is off
};

// What makes a suite the reference benchmark it is named after.
struct SuiteReference {
  std::string benchmark;  // the reference's own name for it, e.g. "gym-aloha AlohaTransferCube-v0"
  std::string package;    // PyPI name of the package whose scenes the tasks load
  std::string version;    // pinned
  std::string protocol;   // how the field runs it (seeds, steps, success), in words
  // The scene files the tasks must load, keyed as a run's provenance keys them (scene_sha256:
  // relative to the embodiments folder); the plan refuses a run whose scene hashes differ.
  std::map<std::string, std::string> scene_sha256;
  std::string parity_test;  // the ctest case that holds rsim's episodes equal to the reference's
};

struct Suite {
  std::string id;
  std::string description;
  std::string embodiment;
  std::vector<std::string> tasks;
  std::int64_t episodes = 0;
  std::int64_t base_seed = 0;
  std::optional<std::int64_t> max_steps;  // default: the task's own episode length
  RenderSettings render;
  // What the suite's score (and the manifest's benchmarks entry) is: the mean over tasks of
  // "success_rate" or of "avg_max_reward" (PushT's average max coverage). SuiteScoreMetrics().
  std::string score = "success_rate";
  std::optional<SuiteReference> reference;
};

// The per-task aggregates a suite's `score` may name.
const std::vector<std::string>& SuiteScoreMetrics();

struct LoadedSuite {
  Suite suite;
  std::filesystem::path file;
};

// `embodiments`: the canonical embodiments (embodiments/registry.h), the closed set of a suite's
// `embodiment`. Throws rsim::InputError on any problem, including an id that is not the file
// stem, or one without a `reference` block that does not start with "rsim_" or names an
// external benchmark (and one with a `reference` block that does start with "rsim_").
LoadedSuite LoadSuite(const std::filesystem::path& file,
                      const std::vector<std::string>& embodiments);
LoadedSuite ParseSuite(const YamlDocument& document, const std::vector<std::string>& embodiments);

// Every suite under `dir` (*.yaml), sorted by id. Throws with every broken file's errors.
std::vector<LoadedSuite> LoadSuites(const std::filesystem::path& dir,
                                    const std::vector<std::string>& embodiments);
// Only the ids (file stems) under `dir`: cheap, used to validate `benchmarks` keys.
std::set<std::string> SuiteIds(const std::filesystem::path& dir);

nlohmann::json SuiteJsonSchema(const std::vector<std::string>& embodiments);

}  // namespace rsim::manifest
