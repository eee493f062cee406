#pragma once

// Policies served over the network with openpi's WebSocket protocol (the one openpi's own
// server, SimplerEnv and RoboArena speak): after the upgrade the server sends one binary
// metadata frame; then, in lockstep, one binary observation map goes out and one action map
// comes back, in MessagePack with msgpack-numpy arrays (net/msgpack_numpy.h). A text frame is
// the server's error. The protocol has no reset, so each episode opens its own connection.
//
// A mapping says which rsim observation goes under which key and which reply key holds the
// chunk; RemoteMappings() lists them, one line each, matching openpi's ALOHA-sim and LIBERO
// examples.

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "net/websocket_client.h"
#include "policies/policy.h"

namespace rsim::policies {

// One camera under one key. In keys, '.' nests maps ("images.cam_high" is images -> cam_high);
// every other character is literal ("observation/image").
struct RemoteImage {
  std::string key;
  std::string feature;            // the robot camera's vla_feature_key, e.g. observation.images.top
  int width = 224, height = 224;  // after openpi's resize-with-pad (aspect kept, zero padding)
  bool channels_first = false;    // uint8 [3, H, W] instead of [H, W, 3]
  bool rotate_180 = false;        // LIBERO's examples flip both axes
};

struct RemoteMapping {
  std::string name;
  std::string embodiment;  // the rsim embodiment it is the default for
  std::string summary;
  std::vector<RemoteImage> images;
  std::string state_key;                // observation.state, as float64 [n]; empty: not sent
  std::string prompt_key;               // the task's description; empty: not sent
  std::string actions_key = "actions";  // the reply's chunk, [chunk, dim]
  // Instead of `images`: every camera the skill requires, as rendered (uint8 HWC, no resize),
  // under its feature key with '/' for '.' ("observation/images/top"). For a server that runs
  // the skill's own model on exactly what the in-process policy sees.
  bool as_rendered = false;
};

// The shipped mappings (policies/remote_policy.cc), one line each.
const std::vector<RemoteMapping>& RemoteMappings();
// The mapping `name`, or null.
const RemoteMapping* FindRemoteMapping(std::string_view name);

// Where and how to reach a served policy.
struct RemoteEndpoint {
  net::WebSocketUrl url;
  const RemoteMapping* mapping = nullptr;
  std::string prompt;  // sent under mapping->prompt_key
  std::chrono::milliseconds connect_timeout{5000};
  std::chrono::milliseconds reply_timeout{60000};
  std::size_t max_message_bytes = std::size_t{64} << 20;
  int connect_attempts = 4;  // per episode, with 100, 200, 400 ms between them
};

// Connects once, reads the metadata frame and closes: the check made before any episode runs.
// Returns the metadata's keys ("{}" or "{reset_pose}"). Throws net::ConnectionError when the
// server cannot be reached, and rsim::Error for a text frame or a metadata frame that is not a
// MessagePack map.
std::string ProbeServer(const RemoteEndpoint& endpoint);

// The policy: PolicyContext::remote must be set. Each Act() sends the mapped observation and
// turns the reply's chunk into action rows. A reply whose chunk is missing, not a numeric
// ndarray, or not [chunk, dim] with dim the bound action width throws InvalidActionError naming
// the shape (the episode ends as action_invalid, before any control); a text frame, a dropped
// connection or malformed MessagePack throws rsim::Error (policy_error). After a failure the
// next episode reconnects with bounded backoff.
std::unique_ptr<Policy> CreateRemotePolicy(const PolicyContext& context);

}  // namespace rsim::policies
