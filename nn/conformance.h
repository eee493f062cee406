#pragma once

// The ONNX node conformance cases (Debian libonnx-testdata) run on rsim's executor: which cases
// concern rsim's ops, running one, the committed skip list, and the Markdown table of results.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace rsim::nn {

// Where Debian's libonnx-testdata puts the node cases.
inline constexpr char kDefaultConformanceDir[] = "/usr/share/libonnx-testdata/data/node";
// The tolerances of the ONNX backend test runner (onnx/backend/test/runner): float outputs pass
// when |actual - expected| <= atol + rtol * |expected|; integer and bool outputs must be exact.
inline constexpr double kConformanceRtol = 1e-3;
inline constexpr double kConformanceAtol = 1e-7;

// One case folder, test_<name>/ with model.onnx and test_data_set_N/.
struct ConformanceCase {
  std::string name;  // the folder name, e.g. "test_softmax_axis_0_expanded"
  std::filesystem::path dir;
  std::string row;               // the table row: the op, or "<Op> (expanded)" for a function body
  std::vector<std::string> ops;  // distinct op types of the graph
};

// The cases under `dir` whose every node is an op in rsim's registry (by name; a version or
// attribute rsim does not implement makes the case fail, to be listed in the skip list), sorted by
// name. Throws rsim::Error if `dir` cannot be read.
std::vector<ConformanceCase> FindConformanceCases(const std::filesystem::path& dir);

struct CaseOutcome {
  bool passed = false;
  std::string detail;  // why it failed: the load error, or the first mismatching output
  int data_sets = 0;
  int converted_from_opset = 0;  // > 0: the case's model was lifted from this opset to 13
};

// Loads, compiles and runs `c` on each of its data sets and compares every output. A model stored
// at an opset below 13 is first lifted to opset 13 with ONNX's own version converter (the ops'
// semantics carry over; rsim itself loads only opsets 13 to 17). Never throws: every problem
// becomes a failed outcome.
CaseOutcome RunConformanceCase(const ConformanceCase& c);

// The skip list: one "test_name: reason" per line, '#' comments and blank lines ignored. Throws
// InputError with file:line for a malformed line, an empty reason, or a name listed twice.
std::map<std::string, std::string> LoadSkipList(const std::filesystem::path& file);

// The conformance table as Markdown: op x passed / skipped / total, then every skipped case with
// its reason and every case that failed without a skip entry.
struct ConformanceReport {
  std::vector<ConformanceCase> cases;
  std::vector<CaseOutcome> outcomes;  // parallel to cases
  std::map<std::string, std::string> skips;
};
std::string ConformanceMarkdown(const ConformanceReport& report, const std::string& data_dir);

}  // namespace rsim::nn
