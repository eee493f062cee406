#include "manifest/suite.h"

#include <algorithm>

#include "manifest/field_reader.h"
#include "manifest/patterns.h"
#include "manifest/vocabulary.h"

namespace rsim::manifest {
namespace {

void ParseRender(ObjectReader& r, RenderSettings& s) {
  r.Default("width", s.width, Integer({.minimum = 16, .maximum = 4096}));
  r.Default("height", s.height, Integer({.minimum = 16, .maximum = 4096}));
  r.Default("shadows", s.shadows, Boolean());
  r.Default("msaa_samples", s.msaa_samples, Integer({.minimum = 0, .maximum = 16}));
}

void ParseReference(ObjectReader& r, SuiteReference& s) {
  r.Required("benchmark", s.benchmark, String({.min_length = 1, .max_length = 200}),
             "the reference's own name for the benchmark");
  r.Required("package", s.package,
             String({.pattern = "^[A-Za-z0-9][A-Za-z0-9._-]*$", .expected = "a PyPI name"}));
  r.Required("version", s.version,
             String({.pattern = "^[0-9][A-Za-z0-9.+-]*$", .expected = "a pinned version"}));
  r.Required("protocol", s.protocol, String({.min_length = 1, .max_length = 500}),
             "how the field runs it: seeds, steps, what counts as success");
  r.Required("scene_sha256", s.scene_sha256,
             MapOf(String({.min_length = 1}),
                   String({.pattern = "^[0-9a-f]{64}$", .expected = "a sha256, 64 hex digits"})),
             "the scene files the tasks load, keyed as a run's scene_sha256 keys them");
  r.Required("parity_test", s.parity_test, String({.min_length = 1}),
             "the ctest case holding rsim's episodes equal to the reference's");
}

void ParseSuiteFields(ObjectReader& r, Suite& s, const std::vector<std::string>& embodiments) {
  r.Required("id", s.id,
             String({.pattern = "^[a-z][a-z0-9_]*$",
                     .expected = "rsim_<lowercase_words> (or, with a reference block, the "
                                 "benchmark's own name), equal to the file name"}));
  r.Required("description", s.description, String({.min_length = 1, .max_length = 500}));
  r.Required("embodiment", s.embodiment, Enum(EnumSet{"embodiment", embodiments}));
  r.Required("tasks", s.tasks,
             ListOf(String({.pattern = "^[a-z][a-z0-9_]*$", .expected = "a task name"}),
                    {.min_items = 1}));
  r.Required("episodes", s.episodes, Integer({.minimum = 1, .maximum = 100000}));
  r.Required("base_seed", s.base_seed, Integer({.minimum = 0}),
             "episode i uses seed base_seed + i");
  r.Optional("max_steps", s.max_steps, Integer({.minimum = 1}));
  r.Default("render", s.render, ObjectOf<RenderSettings>("RenderSettings", ParseRender));
  r.Default("score", s.score, Enum(EnumSet{"score metric", SuiteScoreMetrics()}),
            "the per-task aggregate whose mean over tasks is the suite's score");
  r.Optional("reference", s.reference, ObjectOf<SuiteReference>("SuiteReference", ParseReference),
             "the suite is another project's benchmark, verified equal; only then may its id be "
             "the benchmark's own name");
}

}  // namespace

const std::vector<std::string>& SuiteScoreMetrics() {
  static const std::vector<std::string> kMetrics{"success_rate", "avg_max_reward"};
  return kMetrics;
}

LoadedSuite ParseSuite(const YamlDocument& document, const std::vector<std::string>& embodiments) {
  LoadedSuite loaded;
  loaded.file = document.file;
  Context ctx(document.file);
  ObjectReader reader(ctx, document.root, "");
  ParseSuiteFields(reader, loaded.suite, embodiments);
  reader.Finish();
  const Suite& s = loaded.suite;
  const std::string stem = loaded.file.stem().string();
  if (!s.id.empty() && s.id != stem) {
    ctx.ErrorAtPath("id", "suite id differs from its file name", "'" + s.id + "'",
                    "'" + stem + "' (the file is " + loaded.file.filename().string() + ")");
  }
  const bool rsim_id = s.id.starts_with("rsim_");
  if (s.reference && rsim_id) {
    ctx.ErrorAtPath("id", "a suite with a reference block runs the reference's benchmark",
                    "'" + s.id + "'", "the benchmark's own name, not an rsim_ id");
  } else if (!s.reference && !rsim_id && !s.id.empty() && !document.root["reference"]) {
    // (A reference block that failed to parse has its own errors; the id waits for it.)
    const auto& external = ExternalBenchmarkNames();
    const bool taken = std::find(external.begin(), external.end(), s.id) != external.end();
    ctx.ErrorAtPath("id",
                    taken ? "suite id collides with an external benchmark name"
                          : "a suite of rsim's own scenes has an rsim_ id",
                    s.id,
                    "an rsim_ id (only a suite with a reference block, verified equal to the "
                    "benchmark, carries its name)");
  }
  std::vector<std::string> seen;
  for (std::size_t i = 0; i < s.tasks.size(); ++i) {
    if (std::find(seen.begin(), seen.end(), s.tasks[i]) != seen.end()) {
      ctx.ErrorAtPath("tasks[" + std::to_string(i) + "]", "duplicate task", s.tasks[i],
                      "each task once");
    }
    seen.push_back(s.tasks[i]);
  }
  ctx.ThrowIfErrors();
  return loaded;
}

LoadedSuite LoadSuite(const std::filesystem::path& file,
                      const std::vector<std::string>& embodiments) {
  return ParseSuite(LoadYamlFile(file), embodiments);
}

static std::vector<std::filesystem::path> SuiteFiles(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<LoadedSuite> LoadSuites(const std::filesystem::path& dir,
                                    const std::vector<std::string>& embodiments) {
  std::vector<LoadedSuite> suites;
  std::vector<Diagnostic> errors;
  for (const auto& file : SuiteFiles(dir)) {
    try {
      suites.push_back(LoadSuite(file, embodiments));
    } catch (const InputError& e) {
      errors.insert(errors.end(), e.diagnostics().begin(), e.diagnostics().end());
    }
  }
  if (!errors.empty()) throw InputError(errors);
  return suites;
}

std::set<std::string> SuiteIds(const std::filesystem::path& dir) {
  std::set<std::string> ids;
  for (const auto& file : SuiteFiles(dir)) ids.insert(file.stem().string());
  return ids;
}

nlohmann::json SuiteJsonSchema(const std::vector<std::string>& embodiments) {
  Context ctx = Context::ForSchema();
  Suite s;
  ObjectReader reader(ctx, YAML::Node(), "");
  ParseSuiteFields(reader, s, embodiments);
  nlohmann::json out = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
                        {"$id", "https://rsim.dev/schema/suite-0.1.json"},
                        {"title", "rsim benchmark suite (eval/suites/<id>.yaml)"}};
  out.update(reader.TakeSchema());
  out["$defs"] = ctx.defs();
  return out;
}

}  // namespace rsim::manifest
