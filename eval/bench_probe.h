#pragma once

// `rsim bench`, step 1: probing. The sizes of a run, what it runs on (the machine, the
// revision), and the Python a peer runs under. Shared by the bare loops, the peers and the report.

#include <chrono>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/workspace.h"

namespace rsim::eval::bench {

using Clock = std::chrono::steady_clock;

// Sizes of one run: --quick fits in well under 5 minutes on a 2-core machine.
struct Sizes {
  int repeats = 0;
  int episodes = 0;       // per repeat, per worker
  int frames = 0;         // per repeat, per renderer
  int onnx_calls = 0;     // per repeat, per runtime
  int peer_repeats = 0;   // gym-aloha: its episodes take a minute each on 2 cores
  int peer_steps = 0;     // control steps per gym-aloha episode (and per rsim one beside it)
  int peer_episodes = 0;  // per repeat, per side
};
Sizes SizesFor(bool quick);

double SecondsSince(Clock::time_point start);
// The median; 0 for no values.
double Median(std::vector<double> values);

// A command's whole standard output ("" if it could not run). Only rsim's own commands (git, the
// peer scripts) with shell-quoted paths pass through here, never text from a manifest.
std::string CommandOutput(const std::string& command);
// The first line of a command's output, or "" (git revision, dirty state).
std::string FirstLine(const std::string& command);

// CPU model, logical cores, load average at the start.
nlohmann::json Machine();
// The checkout's git revision and dirty state, and the revision the binary was built from.
nlohmann::json Revision(const Workspace& ws);

// The Python a peer runs under, and the version of the PyPI distribution it needs ("" when none
// imports it): `peer_python` (--peer-python) when given, else the first of .venv-peers
// (scripts/peers/setup_venv.sh), .venv-export and python3 that has it.
struct PeerPython {
  std::string python;
  std::string version;
};
PeerPython FindPeerPython(const Workspace& ws, const std::string& peer_python,
                          const std::string& distribution);

}  // namespace rsim::eval::bench
