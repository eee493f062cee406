#pragma once

// `rsim bench`, step 4: what serving a policy adds to a call. The in-tree ACT's call
// (rskills/act-aloha) in-process, and the same observation sent over openpi's protocol on
// loopback (the `rsim` mapping: the 128x96 frame as rendered and the 14-D state) to a server in
// this process (net/loopback_server.h) that decodes it and answers at once with the chunk the
// in-process call produced. That round trip (encode, two frames, the server's decode, the
// reply's decode and checks) is the overhead: what a served policy costs beyond its own compute.

#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "eval/bench_probe.h"
#include "eval/workspace.h"

namespace rsim::eval::bench {

struct RemoteComparison {
  nlohmann::json overhead_ms = nullptr;  // median round trip to the instant server; null: not run
  nlohmann::json ratio = nullptr;        // median of (in-process + round trip) / in-process
  std::string note;
  nlohmann::json raw = nlohmann::json::object();
};

// Per repeat, each side's median over sizes.onnx_calls calls (after 3 warm-up calls); the sides
// alternate which goes first. Throws rsim::Error if the reply over the wire differs from the
// in-process chunk (then the two paths would not be doing the same work).
RemoteComparison CompareRemote(const Workspace& ws, const Sizes& sizes, std::ostream& out);

}  // namespace rsim::eval::bench
