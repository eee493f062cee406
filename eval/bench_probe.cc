#include "eval/bench_probe.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/strings.h"
#include "eval/build_info.h"

namespace rsim::eval::bench {

using nlohmann::json;

Sizes SizesFor(bool quick) {
  if (quick) {
    return {.repeats = 5,
            .episodes = 2,
            .frames = 20,
            .onnx_calls = 20,
            .peer_repeats = 5,
            .peer_steps = 50,
            .peer_episodes = 1};
  }
  return {.repeats = 11,
          .episodes = 5,
          .frames = 60,
          .onnx_calls = 50,
          .peer_repeats = 5,
          .peer_steps = 400,
          .peer_episodes = 1};
}

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string CommandOutput(const std::string& command) {
  std::string output;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    std::array<char, 4096> buffer{};
    for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) {
      output.append(buffer.data(), n);
    }
    pclose(pipe);
  }
  return output;
}

std::string FirstLine(const std::string& command) {
  std::string line = CommandOutput(command);
  line = line.substr(0, line.find('\n'));
  while (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

json Machine() {
  json machine;
  std::string cpu = "unknown";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(line.find_first_not_of(" \t", colon + 1));
      break;
    }
  }
  machine["cpu_model"] = cpu;
  machine["logical_cores"] = std::thread::hardware_concurrency();
  std::ifstream loadavg("/proc/loadavg");
  std::string load;
  std::getline(loadavg, load);
  machine["loadavg_at_start"] = load;
  return machine;
}

json Revision(const Workspace& ws) {
  const std::string git = "git -C " + ShellQuote(ws.root.string()) + " ";
  std::string head = FirstLine(git + "rev-parse --short=12 HEAD 2>/dev/null");
  if (head.empty()) head = BuildRevision();
  const bool dirty =
      !FirstLine(git + "status --porcelain --untracked-files=no 2>/dev/null").empty();
  return {{"git_revision", head}, {"dirty", dirty}, {"built_from", BuildRevision()}};
}

PeerPython FindPeerPython(const Workspace& ws, const std::string& peer_python,
                          const std::string& distribution) {
  std::vector<std::string> candidates;
  if (!peer_python.empty()) {
    candidates.push_back(peer_python);
  } else {
    for (const char* venv : {".venv-peers", ".venv-export"}) {
      const std::filesystem::path python = ws.root / venv / "bin" / "python";
      if (std::filesystem::exists(python)) candidates.push_back(python.string());
    }
    candidates.push_back("python3");
  }
  for (const std::string& python : candidates) {
    const std::string version =
        FirstLine(ShellQuote(python) + " -c " +
                  ShellQuote("from importlib import metadata; print(metadata.version('" +
                             distribution + "'))") +
                  " 2>/dev/null");
    if (!version.empty()) return {python, version};
  }
  return {candidates.front(), ""};
}

}  // namespace rsim::eval::bench
