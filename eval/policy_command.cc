#include "eval/policy_command.h"

#include <sys/resource.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <map>

#include "core/error.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "eval/workspace.h"
#include "nn/conformance.h"
#include "nn/executor.h"
#include "nn/model.h"
#include "nn/npy.h"

namespace rsim::eval {
namespace {

// Splits "NAME=FILE" at the first '='; the name is empty for a plain FILE.
std::pair<std::string, std::string> SplitBinding(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) return {"", text};
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::string Names(const std::vector<nn::ValueInfo>& values) {
  std::string names;
  for (const nn::ValueInfo& v : values) names += (names.empty() ? "" : ", ") + v.name;
  return names;
}

// A --input/--output binding "NAME=FILE" (or a bare FILE for a one-value model) resolved to the
// value's index in `values`; `kind` is "input" or "output". Throws InputError naming the flag, the
// binding and the model's value names.
struct Binding {
  std::size_t index = 0;
  std::string file;
};
Binding ResolveBinding(const std::string& binding, const std::vector<nn::ValueInfo>& values,
                       const std::string& kind) {
  auto [name, file] = SplitBinding(binding);
  const std::string flag = "--" + kind + " " + binding;
  if (name.empty()) {
    if (values.size() != 1) {
      ThrowInputError(flag,
                      "the " + kind + " needs a name: the model has " +
                          std::to_string(values.size()) + " " + kind + "s",
                      "NAME=FILE.npy with NAME one of: " + Names(values));
    }
    name = values[0].name;
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i].name == name) return {i, file};
  }
  ThrowInputError(flag, "the model has no " + kind + " named '" + name + "'",
                  "one of: " + Names(values));
}

// The first values of a tensor, for printing.
std::string Preview(const nn::Tensor& t) {
  std::ostringstream text;
  text << std::setprecision(6);
  const std::int64_t n = std::min<std::int64_t>(t.size(), 8);
  nn::VisitDType<float, double, std::int32_t, std::int64_t, std::uint8_t, bool>(
      t.dtype(), "output", [&](auto tag) {
        using T = decltype(tag);
        const T* v = t.data<T>();
        for (std::int64_t i = 0; i < n; ++i) text << (i > 0 ? " " : "") << +v[i];
      });
  if (t.size() > n) text << " ...";
  return text.str();
}

int Inspect(const PolicyOptions& options, std::ostream& out, std::ostream& err) {
  const nn::Model model = nn::Model::Load(options.model);
  out << "model     " << model.origin() << '\n'
      << "format    ir_version " << model.ir_version() << ", opset " << model.opset()
      << " (default domain)\n"
      << "producer  "
      << (model.producer_name().empty() ? "(none)"
                                        : model.producer_name() + " " + model.producer_version())
      << '\n';
  std::int64_t nodes = 0;
  for (const auto& [op, count] : model.op_histogram()) nodes += count;
  out << "graph     " << (model.graph_name().empty() ? "(unnamed)" : model.graph_name()) << ": "
      << nodes << " nodes, " << model.parameter_count() << " parameters in "
      << model.initializers().size() << " initializers\n";
  out << "inputs\n";
  for (const nn::ValueInfo& v : model.inputs())
    out << "  " << v.name << "  " << v.TypeString() << '\n';
  out << "outputs\n";
  for (const nn::ValueInfo& v : model.outputs()) {
    out << "  " << v.name << "  " << v.TypeString() << '\n';
  }
  out << "metadata" << (model.metadata().empty() ? "  (none)" : "") << '\n';
  for (const auto& [key, value] : model.metadata()) out << "  " << key << ": " << value << '\n';
  out << "ops\n";
  for (const auto& [op, count] : model.op_histogram()) {
    out << "  " << std::left << std::setw(24) << op << ' ' << count << '\n';
  }
  try {
    const nn::Executor executor(model);
    out << "runtime   supported: " << executor.node_count() << " nodes to run, "
        << executor.folded_count() << " folded at load\n";
    return kExitOk;
  } catch (const InputError& e) {
    out << "runtime   NOT supported: " << e.diagnostics().size() << " problem"
        << (e.diagnostics().size() == 1 ? "" : "s") << '\n';
    for (const Diagnostic& d : e.diagnostics()) err << d.Format() << '\n';
    return kExitMismatch;
  }
}

// Time per op type, most expensive first, with its share and node count.
void PrintProfile(const std::vector<nn::Executor::NodeTime>& nodes, std::ostream& out) {
  struct OpTime {
    double ms = 0;
    int nodes = 0;
  };
  std::map<std::string, OpTime> by_op;
  double total = 0;
  long calls = 1;
  for (const auto& node : nodes) {
    OpTime& op = by_op[node.op];
    const double per_call = node.calls > 0 ? node.total_ms / static_cast<double>(node.calls) : 0;
    op.ms += per_call;
    ++op.nodes;
    total += per_call;
    calls = std::max(calls, node.calls);
  }
  std::vector<std::pair<std::string, OpTime>> sorted(by_op.begin(), by_op.end());
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.second.ms > b.second.ms; });
  out << "profile   mean ms per call by op over " << calls << " calls (sum " << std::fixed
      << std::setprecision(4) << total << " ms)\n";
  for (const auto& [op, time] : sorted) {
    out << "  " << std::left << std::setw(22) << op << std::right << std::setw(9) << time.ms
        << " ms " << std::setw(5) << std::setprecision(1) << 100.0 * time.ms / total << "%  "
        << time.nodes << " node(s)\n"
        << std::setprecision(4);
  }
  std::vector<nn::Executor::NodeTime> slowest = nodes;
  std::sort(slowest.begin(), slowest.end(),
            [](const auto& a, const auto& b) { return a.total_ms > b.total_ms; });
  slowest.resize(std::min<std::size_t>(slowest.size(), 8));
  out << "  slowest nodes:\n";
  for (const auto& node : slowest) {
    const double per_call = node.calls > 0 ? node.total_ms / static_cast<double>(node.calls) : 0;
    out << "    " << std::setw(9) << per_call << " ms  " << node.op << "  " << node.name << '\n';
  }
  out << std::defaultfloat;
}

// The process's peak resident memory so far, MiB (getrusage: Linux reports KiB).
double PeakResidentMib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

int Run(const PolicyOptions& options, std::ostream& out) {
  const double before_load_mib = PeakResidentMib();
  const nn::Model model = nn::Model::Load(options.model);
  nn::Executor executor(model);
  const double loaded_mib = PeakResidentMib();
  std::vector<nn::Tensor> tensors(executor.inputs().size());
  std::vector<bool> given(executor.inputs().size(), false);
  for (const std::string& binding : options.inputs) {
    const auto [index, file] = ResolveBinding(binding, executor.inputs(), "input");
    if (given[index]) {
      ThrowInputError("--input " + binding,
                      "input '" + executor.inputs()[index].name + "' given twice", "once");
    }
    tensors[index] = nn::ReadNpy(file);
    given[index] = true;
  }
  for (std::size_t i = 0; i < given.size(); ++i) {
    if (!given[i]) {
      ThrowInputError("--input", "no file for input '" + executor.inputs()[i].name + "'",
                      "--input " + executor.inputs()[i].name + "=FILE.npy (" +
                          executor.inputs()[i].TypeString() + ")");
    }
  }
  // where each output goes, checked before running
  std::vector<std::string> destinations(executor.outputs().size());
  for (const std::string& binding : options.outputs) {
    const auto [index, file] = ResolveBinding(binding, executor.outputs(), "output");
    destinations[index] = file;
  }
  if (options.repeat < 1) {
    ThrowInputError("--repeat", "must be at least 1", "a positive count", {},
                    std::to_string(options.repeat));
  }
  std::vector<const nn::Tensor*> pointers;
  for (const nn::Tensor& t : tensors) pointers.push_back(&t);
  using Clock = std::chrono::steady_clock;
  executor.Run(pointers);  // the first call sizes every buffer
  if (options.repeat > 1) {
    std::vector<double> times_ms;
    for (int i = 1; i < options.repeat; ++i) {
      const Clock::time_point start = Clock::now();
      executor.Run(pointers);
      times_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    }
    if (options.profile) {
      // Separate calls: reading the clock per node would tint the latency above.
      executor.set_profiling(true);
      for (int i = 1; i < options.repeat; ++i) executor.Run(pointers);
      PrintProfile(executor.node_times(), out);
      executor.set_profiling(false);
    }
    std::sort(times_ms.begin(), times_ms.end());
    out << "latency   median " << std::fixed << std::setprecision(4)
        << times_ms[times_ms.size() / 2] << " ms, min " << times_ms.front() << " ms over "
        << times_ms.size() << " calls after one warm-up (1 thread)\n"
        << "memory    peak resident " << std::setprecision(1) << before_load_mib
        << " MiB before loading, " << loaded_mib << " MiB loaded, " << PeakResidentMib()
        << " MiB after the calls\n"
        << std::defaultfloat;
  }
  for (std::size_t i = 0; i < executor.outputs().size(); ++i) {
    const nn::Tensor& t = executor.output(i);
    out << executor.outputs()[i].name << "  " << nn::DTypeName(t.dtype())
        << nn::ShapeString(t.shape());
    if (!destinations[i].empty()) {
      nn::WriteNpy(destinations[i], t);
      out << "  -> " << destinations[i] << '\n';
    } else {
      out << "  " << Preview(t) << '\n';
    }
  }
  return kExitOk;
}

int Conformance(const PolicyOptions& options, std::ostream& out, std::ostream& err) {
  const std::string data_dir =
      options.data_dir.empty() ? nn::kDefaultConformanceDir : options.data_dir;
  const std::string skips_file =
      options.skips.empty() ? (Workspace::Discover().root / "nn" / "conformance_skips.txt").string()
                            : options.skips;
  nn::ConformanceReport report;
  report.skips = nn::LoadSkipList(skips_file);
  report.cases = nn::FindConformanceCases(data_dir);
  int failed = 0, passed = 0;
  for (const nn::ConformanceCase& c : report.cases) {
    report.outcomes.push_back(nn::RunConformanceCase(c));
    const bool skipped = report.skips.count(c.name) != 0;
    if (report.outcomes.back().passed) {
      ++passed;
      if (skipped) err << "note: " << c.name << " passes but is in the skip list\n";
    } else if (!skipped) {
      ++failed;
      err << "FAIL " << c.name << ": " << report.outcomes.back().detail << '\n';
    }
  }
  out << report.cases.size() << " cases for rsim's ops: " << passed << " passed, "
      << report.cases.size() - static_cast<std::size_t>(passed) - static_cast<std::size_t>(failed)
      << " skipped, " << failed << " failed\n";
  if (!options.markdown.empty()) {
    std::ofstream md(options.markdown, std::ios::trunc);
    md << nn::ConformanceMarkdown(report, data_dir);
    md.close();
    if (!md) throw Error(options.markdown + ": cannot write the table");
    out << "wrote " << options.markdown << '\n';
  }
  return failed == 0 ? kExitOk : kExitGateFailed;
}

}  // namespace

void AddPolicyFlags(CLI::App& policy_command, PolicyOptions& options) {
  CLI::App* policy = &policy_command;
  policy->require_subcommand(1);
  CLI::App* inspect = policy->add_subcommand(
      "inspect",
      "Print a model's format, inputs/outputs, metadata, op histogram and the nodes "
      "rsim cannot run (exit 3 if any)");
  inspect->add_option("model", options.model, "MODEL.onnx")->required();
  inspect->callback([&options] { options.action = "inspect"; });
  CLI::App* run = policy->add_subcommand("run", "Run a model on .npy inputs");
  run->add_option("model", options.model, "MODEL.onnx")->required();
  run->add_option("--input", options.inputs, "NAME=FILE.npy (FILE.npy for a one-input model)")
      ->required();
  run->add_option("--output", options.outputs,
                  "NAME=FILE.npy (FILE.npy for a one-output model); without it outputs are "
                  "printed");
  run->add_flag("--profile", options.profile,
                "With --repeat: also print the time per op type (a second round of calls)");
  run->add_option("--repeat", options.repeat,
                  "Run N times and print the per-call latency and peak resident memory")
      ->capture_default_str();
  run->callback([&options] { options.action = "run"; });
  CLI::App* conformance = policy->add_subcommand(
      "conformance",
      "Run the ONNX node conformance cases of rsim's ops (exit 1 on a failure "
      "without a skip entry)");
  conformance->add_option("--markdown", options.markdown,
                          "Write the table (docs/onnx_conformance.md)");
  conformance->add_option(
      "--data", options.data_dir,
      std::string("ONNX node cases (default ") + nn::kDefaultConformanceDir + ")");
  conformance->add_option("--skips", options.skips,
                          "Skip list (default: the installed nn/conformance_skips.txt)");
  conformance->callback([&options] { options.action = "conformance"; });
}

int RunPolicyCli(const Workspace&, const PolicyOptions& o, std::ostream& out, std::ostream& err) {
  return PolicyCommand(o, out, err);
}

int PolicyCommand(const PolicyOptions& options, std::ostream& out, std::ostream& err) {
  if (options.action == "inspect") return Inspect(options, out, err);
  if (options.action == "run") return Run(options, out);
  if (options.action == "conformance") return Conformance(options, out, err);
  err << "rsim policy: give a subcommand: inspect, run or conformance\n";
  return kExitBadInput;
}

}  // namespace rsim::eval
