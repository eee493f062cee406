#include "nn/conformance.h"

#include <onnx/onnx_pb.h>
#include <onnx/version_converter/convert.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "nn/executor.h"
#include "nn/kernel.h"
#include "nn/model.h"
#include "nn/proto_tensor.h"

namespace rsim::nn {
namespace {

namespace fs = std::filesystem;

// The distinct op types of a model file's graph, or nullopt if it does not parse.
std::optional<std::vector<std::string>> GraphOps(const fs::path& model_file) {
  std::ifstream in(model_file, std::ios::binary);
  if (!in) return std::nullopt;
  onnx::ModelProto proto;
  if (!proto.ParseFromIstream(&in)) return std::nullopt;
  std::set<std::string> ops;
  for (const onnx::NodeProto& node : proto.graph().node()) {
    ops.insert(node.domain().empty() || node.domain() == "ai.onnx"
                   ? node.op_type()
                   : node.domain() + "." + node.op_type());
  }
  return std::vector<std::string>(ops.begin(), ops.end());
}

// Numbered files prefix_0.pb, prefix_1.pb, ... in `dir`, in order.
std::vector<fs::path> NumberedFiles(const fs::path& dir, const std::string& prefix) {
  std::vector<fs::path> files;
  for (int k = 0;; ++k) {
    const fs::path f = dir / (prefix + "_" + std::to_string(k) + ".pb");
    if (!fs::is_regular_file(f)) break;
    files.push_back(f);
  }
  return files;
}

// Empty if `actual` matches `expected`, else what differs.
std::string Compare(const Tensor& actual, const Tensor& expected) {
  if (actual.dtype() != expected.dtype()) {
    return "element type " + std::string(DTypeName(actual.dtype())) + ", expected " +
           std::string(DTypeName(expected.dtype()));
  }
  if (actual.shape() != expected.shape()) {
    return "shape " + ShapeString(actual.shape()) + ", expected " + ShapeString(expected.shape());
  }
  std::string mismatch;
  VisitDType<float, double, std::int32_t, std::int64_t, std::uint8_t, bool>(
      actual.dtype(), "output", [&](auto tag) {
        using T = decltype(tag);
        const T* a = actual.data<T>();
        const T* e = expected.data<T>();
        for (std::int64_t i = 0; i < actual.size(); ++i) {
          bool ok = false;
          if constexpr (std::is_floating_point_v<T>) {
            const double x = static_cast<double>(a[i]);
            const double y = static_cast<double>(e[i]);
            ok = (std::isnan(x) && std::isnan(y)) || x == y ||
                 std::fabs(x - y) <= kConformanceAtol + kConformanceRtol * std::fabs(y);
          } else {
            ok = a[i] == e[i];
          }
          if (!ok) {
            std::ostringstream msg;
            msg.precision(9);
            msg << "element " << i << " is " << +a[i] << ", expected " << +e[i];
            mismatch = msg.str();
            return;
          }
        }
      });
  return mismatch;
}

}  // namespace

std::vector<ConformanceCase> FindConformanceCases(const fs::path& dir) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) throw Error(dir.string() + ": cannot read the conformance data: " + ec.message());
  std::vector<fs::path> dirs;
  for (const fs::directory_entry& entry : it) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name.rfind("test_", 0) == 0) dirs.push_back(entry.path());
  }
  std::sort(dirs.begin(), dirs.end());
  std::vector<ConformanceCase> cases;
  for (const fs::path& d : dirs) {
    const std::optional<std::vector<std::string>> ops = GraphOps(d / "model.onnx");
    if (!ops || ops->empty()) continue;
    const bool all_claimed = std::all_of(
        ops->begin(), ops->end(), [](const std::string& op) { return FindOp(op) != nullptr; });
    if (!all_claimed) continue;
    ConformanceCase c;
    c.name = d.filename().string();
    c.dir = d;
    c.ops = *ops;
    c.row = ops->size() == 1 ? ops->front() : std::string();
    const std::string suffix = "_expanded";
    if (c.row.empty() && c.name.size() > suffix.size() &&
        c.name.compare(c.name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      // a function body: name the row after the op of the unexpanded case
      const fs::path sibling = d.parent_path() / c.name.substr(0, c.name.size() - suffix.size());
      const std::optional<std::vector<std::string>> sibling_ops = GraphOps(sibling / "model.onnx");
      if (sibling_ops && sibling_ops->size() == 1) c.row = sibling_ops->front() + " (expanded)";
    }
    if (c.row.empty()) {
      for (const std::string& op : *ops) c.row += (c.row.empty() ? "" : "+") + op;
    }
    cases.push_back(std::move(c));
  }
  return cases;
}

CaseOutcome RunConformanceCase(const ConformanceCase& c) {
  CaseOutcome outcome;
  try {
    const fs::path file = c.dir / "model.onnx";
    std::ifstream in(file, std::ios::binary);
    onnx::ModelProto proto;
    if (!in || !proto.ParseFromIstream(&in)) {
      outcome.detail = file.string() + ": cannot read the model";
      return outcome;
    }
    int opset = 0;
    for (const onnx::OperatorSetIdProto& id : proto.opset_import()) {
      if (id.domain().empty() || id.domain() == "ai.onnx") opset = static_cast<int>(id.version());
    }
    if (opset > 0 && opset < kMinOpset) {
      try {
        proto = onnx::version_conversion::ConvertVersion(proto, kMinOpset);
      } catch (const std::exception& e) {
        outcome.detail = "stored at opset " + std::to_string(opset) +
                         ", and ONNX's version converter cannot lift it to " +
                         std::to_string(kMinOpset) + ": " + e.what();
        return outcome;
      }
      outcome.converted_from_opset = opset;
    }
    const Model model = Model::FromBytes(proto.SerializeAsString(), file.string());
    Executor executor(model);
    std::vector<fs::path> sets;
    for (const fs::directory_entry& entry : fs::directory_iterator(c.dir)) {
      if (entry.is_directory() &&
          entry.path().filename().string().rfind("test_data_set_", 0) == 0) {
        sets.push_back(entry.path());
      }
    }
    std::sort(sets.begin(), sets.end());
    if (sets.empty()) {
      outcome.detail = "no test_data_set_* folder";
      return outcome;
    }
    for (const fs::path& set : sets) {
      std::vector<Tensor> inputs;
      for (const fs::path& f : NumberedFiles(set, "input"))
        inputs.push_back(ReadTensorProtoFile(f));
      std::vector<Tensor> expected;
      for (const fs::path& f : NumberedFiles(set, "output")) {
        expected.push_back(ReadTensorProtoFile(f));
      }
      std::vector<const Tensor*> pointers;
      for (const Tensor& t : inputs) pointers.push_back(&t);
      executor.Run(pointers);
      if (expected.size() != executor.outputs().size()) {
        outcome.detail = set.filename().string() + ": " + std::to_string(expected.size()) +
                         " expected outputs for " + std::to_string(executor.outputs().size()) +
                         " model outputs";
        return outcome;
      }
      for (std::size_t k = 0; k < expected.size(); ++k) {
        const std::string diff = Compare(executor.output(k), expected[k]);
        if (!diff.empty()) {
          outcome.detail =
              set.filename().string() + ": output '" + executor.outputs()[k].name + "': " + diff;
          return outcome;
        }
      }
      ++outcome.data_sets;
    }
    outcome.passed = true;
  } catch (const std::exception& e) {
    outcome.detail = e.what();
  }
  return outcome;
}

std::map<std::string, std::string> LoadSkipList(const fs::path& file) {
  std::ifstream in(file);
  if (!in) ThrowInputError(file.string(), "cannot open the skip list", "a readable file");
  std::map<std::string, std::string> skips;
  std::vector<Diagnostic> problems;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    Diagnostic d;
    d.file = file.string();
    d.line = number;
    d.column = static_cast<int>(first) + 1;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) {
      d.what = "malformed skip entry";
      d.got = line;
      d.expected = "test_<case>: <reason>";
      problems.push_back(d);
      continue;
    }
    std::string name = line.substr(first, colon - first);
    while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.pop_back();
    const std::size_t reason_at = line.find_first_not_of(" \t", colon + 1);
    const std::string reason = reason_at == std::string::npos ? "" : line.substr(reason_at);
    if (name.rfind("test_", 0) != 0 || name.find_first_of(" \t") != std::string::npos) {
      d.what = "the case name must be one word starting with test_";
      d.got = "'" + name + "'";
      problems.push_back(d);
    } else if (reason.empty()) {
      d.what = "skip entry for " + name + " gives no reason";
      d.expected = "test_<case>: <reason>";
      problems.push_back(d);
    } else if (!skips.emplace(name, reason).second) {
      d.what = name + " is listed twice";
      problems.push_back(d);
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return skips;
}

std::string ConformanceMarkdown(const ConformanceReport& report, const std::string& data_dir) {
  struct Row {
    int passed = 0, skipped = 0, failed = 0, total = 0;
  };
  std::map<std::string, Row> rows;
  int passed = 0, skipped = 0, failed = 0, lifted = 0;
  for (std::size_t i = 0; i < report.cases.size(); ++i) {
    if (report.outcomes[i].passed && report.outcomes[i].converted_from_opset > 0) ++lifted;
    Row& row = rows[report.cases[i].row];
    ++row.total;
    if (report.skips.count(report.cases[i].name) != 0) {
      ++row.skipped;
      ++skipped;
    } else if (report.outcomes[i].passed) {
      ++row.passed;
      ++passed;
    } else {
      ++row.failed;
      ++failed;
    }
  }
  std::ostringstream md;
  md << "# ONNX conformance of rsim's executor\n\n"
     << "Generated by `rsim policy conformance --markdown docs/onnx_conformance.md`; do not edit "
        "by "
        "hand.\n\n"
     << "The cases are the ONNX project's node tests (Debian `libonnx-testdata` 1.12, `" << data_dir
     << "`) whose every node is an op in rsim's registry (`nn/ops/registry.cc`). Each runs every "
        "data set and compares every output: shapes and element types exactly, integers and bools "
        "exactly, floats with the ONNX backend runner's tolerance |actual - expected| <= "
     << kConformanceAtol << " + " << kConformanceRtol
     << " * |expected|. Skipped cases are listed in `nn/conformance_skips.txt` with their reason; "
        "the test `ConformanceTest` fails on any other case that does not pass.\n\n"
     << "**" << passed << " passed, " << skipped << " skipped, " << failed << " failed** of "
     << report.cases.size() << " cases. " << lifted
     << " of the passed cases are stored at an opset below 13; they run after ONNX's own version "
        "converter lifts them to opset 13 (rsim itself loads opsets 13 to 17 only).\n\n"
     << "| op | passed | skipped | failed | total |\n|---|---:|---:|---:|---:|\n";
  for (const auto& [name, row] : rows) {
    md << "| " << name << " | " << row.passed << " | " << row.skipped << " | " << row.failed
       << " | " << row.total << " |\n";
  }
  md << "\n## Skipped cases\n\n| case | reason |\n|---|---|\n";
  for (std::size_t i = 0; i < report.cases.size(); ++i) {
    const auto it = report.skips.find(report.cases[i].name);
    if (it != report.skips.end()) md << "| " << it->first << " | " << it->second << " |\n";
  }
  if (failed > 0) {
    md << "\n## Failed cases\n\n| case | problem |\n|---|---|\n";
    for (std::size_t i = 0; i < report.cases.size(); ++i) {
      if (report.skips.count(report.cases[i].name) == 0 && !report.outcomes[i].passed) {
        std::string detail = report.outcomes[i].detail;
        std::replace(detail.begin(), detail.end(), '\n', ' ');
        std::replace(detail.begin(), detail.end(), '|', '/');
        md << "| " << report.cases[i].name << " | " << detail << " |\n";
      }
    }
  }
  return md.str();
}

}  // namespace rsim::nn
