#include "policies/remote_policy.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "net/msgpack_numpy.h"

namespace rsim::policies {
// To ship a mapping: add ONE line below. openpi's examples: aloha_sim sends state (14,) and
// images.cam_high as uint8 CHW 224 x 224 (examples/aloha_sim); libero sends observation/image
// and observation/wrist_image as uint8 HWC 224 x 224 rotated 180 degrees, observation/state and
// the prompt (examples/libero). `rsim` sends what rsim's in-process policies see, unresized.
const std::vector<RemoteMapping>& RemoteMappings() {
  static const std::vector<RemoteMapping> kMappings = {
      {"aloha_sim",
       "aloha",
       "openpi ALOHA sim: state, images.cam_high (uint8 CHW 224x224)",
       {{"images.cam_high", "observation.images.top", 224, 224, true, false}},
       "state",
       "",
       "actions"},
      {"libero",
       "franka_panda",
       "openpi LIBERO: observation/image + wrist (HWC 224x224, rotated), state, prompt",
       {{"observation/image", "observation.images.camera1", 224, 224, false, true},
        {"observation/wrist_image", "observation.images.camera2", 224, 224, false, true}},
       "observation/state",
       "prompt",
       "actions"},
      {"rsim",
       "",
       "rsim's own: observation/images/<camera> (uint8 HWC as rendered), observation/state, prompt",
       {},
       "observation/state",
       "prompt",
       "actions",
       true},
  };
  return kMappings;
}

const RemoteMapping* FindRemoteMapping(std::string_view name) {
  for (const RemoteMapping& m : RemoteMappings()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

namespace {

using std::chrono::milliseconds;

// openpi's resize_with_pad: scale to fit inside width x height keeping the aspect ratio
// (bilinear), centre, pad with zeros; then the layout the server expects.
void ResizeWithPad(const ImageView& view, const RemoteImage& spec, std::vector<std::byte>& out) {
  const cv::Mat src(view.height, view.width, CV_8UC3, const_cast<std::uint8_t*>(view.rgb.data()));
  const double scale = std::min(static_cast<double>(spec.width) / view.width,
                                static_cast<double>(spec.height) / view.height);
  const int w = std::max(1, static_cast<int>(std::lround(view.width * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(view.height * scale)));
  cv::Mat resized;
  cv::resize(src, resized, cv::Size(w, h), 0, 0, cv::INTER_LINEAR);
  cv::Mat padded(spec.height, spec.width, CV_8UC3, cv::Scalar(0, 0, 0));
  resized.copyTo(padded(cv::Rect((spec.width - w) / 2, (spec.height - h) / 2, w, h)));
  if (spec.rotate_180) cv::rotate(padded, padded, cv::ROTATE_180);
  out.resize(static_cast<std::size_t>(spec.width) * spec.height * 3);
  auto* dst = reinterpret_cast<std::uint8_t*>(out.data());
  const std::size_t plane = static_cast<std::size_t>(spec.width) * spec.height;
  for (int y = 0; y < spec.height; ++y) {
    const std::uint8_t* row = padded.ptr<std::uint8_t>(y);
    for (int x = 0; x < spec.width; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * spec.width + x;
      for (int c = 0; c < 3; ++c) {
        dst[spec.channels_first ? c * plane + p : p * 3 + c] = row[x * 3 + c];
      }
    }
  }
}

// The observation keys as a tree: '.' nests maps.
struct KeyTree {
  struct Node {
    std::string name;
    int leaf = -1;  // index into the leaves, or -1 for a map
    std::vector<Node> children;
  };
  Node root;
  void Add(const std::string& key, int leaf) {
    Node* node = &root;
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = key.find('.', start);
      const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
      auto it = std::find_if(node->children.begin(), node->children.end(),
                             [&](const Node& n) { return n.name == part; });
      if (it == node->children.end()) {
        node->children.push_back({part, -1, {}});
        it = node->children.end() - 1;
      }
      node = &*it;
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    node->leaf = leaf;
  }
};

class RemotePolicy final : public Policy {
 public:
  explicit RemotePolicy(const PolicyContext& context)
      : endpoint_(*context.remote), dim_(static_cast<int>(context.actions.dim())) {
    const RemoteMapping& m = *endpoint_.mapping;
    for (std::size_t i = 0; i < m.images.size(); ++i) keys_.Add(m.images[i].key, Leaf(kImage, i));
    if (!m.state_key.empty()) keys_.Add(m.state_key, Leaf(kState, 0));
    if (!m.prompt_key.empty()) keys_.Add(m.prompt_key, Leaf(kPrompt, 0));
    pixels_.resize(m.images.size());
  }

  void Reset(std::uint64_t) override { Disconnect(); }

  void Act(const Observation& observation, ActionChunk& chunk) override {
    if (!client_) Connect();
    try {
      const std::string request = Encode(observation);
      client_->SendBinary(AsBytes(request), endpoint_.reply_timeout);
      net::WebSocketMessage reply = client_->Receive(endpoint_.reply_timeout);
      if (reply.text) {
        Disconnect();
        throw Error("the server replied with an error: " + FirstLine(reply.payload));
      }
      ReadChunk(net::Decode(AsBytes(reply.payload), Limits()), chunk);
    } catch (const net::ConnectionError&) {
      Disconnect();  // the next episode reconnects
      throw;
    } catch (const net::DecodeError& e) {
      Disconnect();
      throw Error(std::string("the server's reply is not a msgpack-numpy message: ") + e.what());
    }
  }

 private:
  enum LeafKind { kImage, kState, kPrompt };
  int Leaf(LeafKind kind, std::size_t index) {
    leaves_.push_back({kind, index});
    return static_cast<int>(leaves_.size()) - 1;
  }

  net::DecodeLimits Limits() const {
    net::DecodeLimits limits;
    limits.max_bytes = endpoint_.max_message_bytes;
    return limits;
  }

  static std::span<const std::byte> AsBytes(const std::string& s) {
    return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
  }

  static std::string FirstLine(const std::string& text) {
    const std::size_t end = text.find('\n');
    std::string line = text.substr(0, std::min<std::size_t>(end, 300));
    return line.empty() ? "(an empty text frame)" : line;
  }

  void Connect() {
    std::string last;
    milliseconds pause{100};
    for (int attempt = 1; attempt <= endpoint_.connect_attempts; ++attempt) {
      try {
        client_ = std::make_unique<net::WebSocketClient>(endpoint_.url, endpoint_.connect_timeout,
                                                         endpoint_.max_message_bytes);
        const net::WebSocketMessage metadata = client_->Receive(endpoint_.connect_timeout);
        if (metadata.text) throw Error("the server sent an error: " + FirstLine(metadata.payload));
        return;
      } catch (const Error& e) {
        client_.reset();
        last = e.what();
      }
      if (attempt < endpoint_.connect_attempts) {
        std::this_thread::sleep_for(pause);
        pause *= 2;
      }
    }
    throw net::ConnectionError("no connection to the policy server after " +
                               std::to_string(endpoint_.connect_attempts) + " attempts: " + last);
  }

  void Disconnect() {
    if (client_) client_->Close(milliseconds(200));
    client_.reset();
  }

  std::string Encode(const Observation& observation) {
    const RemoteMapping& m = *endpoint_.mapping;
    if (m.as_rendered) return EncodeAsRendered(observation);
    for (std::size_t i = 0; i < m.images.size(); ++i) {
      const auto view =
          std::find_if(observation.images.begin(), observation.images.end(),
                       [&](const ImageView& v) { return v.feature_key == m.images[i].feature; });
      if (view == observation.images.end()) {
        throw Error("mapping " + m.name + ": no rendered camera for " + m.images[i].feature);
      }
      ResizeWithPad(*view, m.images[i], pixels_[i]);
    }
    writer_.Take();
    Write(keys_.root, observation);
    return writer_.Take();
  }

  // One flat map: the frames as rendered, the state, the prompt (RemoteMapping::as_rendered).
  std::string EncodeAsRendered(const Observation& observation) {
    const RemoteMapping& m = *endpoint_.mapping;
    writer_.Take();
    writer_.BeginMap(observation.images.size() + (m.state_key.empty() ? 0 : 1) +
                     (m.prompt_key.empty() ? 0 : 1));
    for (const ImageView& view : observation.images) {
      std::string key = view.feature_key;
      std::replace(key.begin(), key.end(), '.', '/');
      writer_.Key(key);
      const std::int64_t hwc[] = {view.height, view.width, 3};
      writer_.Array("|u1", hwc, std::as_bytes(view.rgb));
    }
    if (!m.state_key.empty()) {
      writer_.Key(m.state_key);
      const std::int64_t shape[] = {static_cast<std::int64_t>(observation.state.size())};
      writer_.Array("<f8", shape, std::as_bytes(observation.state));
    }
    if (!m.prompt_key.empty()) {
      writer_.Key(m.prompt_key);
      writer_.String(endpoint_.prompt);
    }
    return writer_.Take();
  }

  void Write(const KeyTree::Node& node, const Observation& observation) {
    if (node.leaf < 0) {
      writer_.BeginMap(node.children.size());
      for (const KeyTree::Node& child : node.children) {
        writer_.Key(child.name);
        Write(child, observation);
      }
      return;
    }
    const auto [kind, index] = leaves_[static_cast<std::size_t>(node.leaf)];
    if (kind == kImage) {
      const RemoteImage& spec = endpoint_.mapping->images[index];
      const std::int64_t chw[] = {3, spec.height, spec.width};
      const std::int64_t hwc[] = {spec.height, spec.width, 3};
      writer_.Array("|u1", spec.channels_first ? std::span<const std::int64_t>(chw) : hwc,
                    pixels_[index]);
    } else if (kind == kState) {
      const std::int64_t shape[] = {static_cast<std::int64_t>(observation.state.size())};
      writer_.Array("<f8", shape, std::as_bytes(observation.state));
    } else {
      writer_.String(endpoint_.prompt);
    }
  }

  void ReadChunk(const net::Value& reply, ActionChunk& chunk) const {
    const std::string& key = endpoint_.mapping->actions_key;
    const net::Value* actions = reply.Find(key);
    if (actions == nullptr) {
      std::string keys;
      for (const auto& [k, unused] : reply.entries) keys += (keys.empty() ? "" : ", ") + k;
      throw InvalidActionError("the reply has no '" + key + "' (it is a " +
                               std::string(reply.KindName()) +
                               " with keys: " + (keys.empty() ? "none" : keys) + ")");
    }
    if (actions->kind != net::Value::Kind::kNdArray) {
      throw InvalidActionError("reply '" + key + "' is a " + std::string(actions->KindName()) +
                               "; expected an ndarray [chunk, " + std::to_string(dim_) + "]");
    }
    const net::NdArray& a = actions->array;
    const bool floating = a.dtype == "<f4" || a.dtype == "<f8" || a.dtype == "<f2";
    if (!floating || a.shape.size() != 2 || a.shape[0] < 1 || a.shape[1] != dim_) {
      throw InvalidActionError("reply '" + key + "' is " + a.Describe() + "; expected a float " +
                               "chunk [chunk >= 1, " + std::to_string(dim_) +
                               "] for the bound action groups");
    }
    const std::vector<double> values = a.ToDoubles();
    chunk.Resize(static_cast<int>(a.shape[0]), dim_);
    std::copy(values.begin(), values.end(), chunk.values.begin());
  }

  const RemoteEndpoint& endpoint_;
  const int dim_;
  KeyTree keys_;
  std::vector<std::pair<LeafKind, std::size_t>> leaves_;
  std::vector<std::vector<std::byte>> pixels_;
  net::MessageWriter writer_;
  std::unique_ptr<net::WebSocketClient> client_;
};

}  // namespace

std::string ProbeServer(const RemoteEndpoint& endpoint) {
  net::WebSocketClient client(endpoint.url, endpoint.connect_timeout, endpoint.max_message_bytes);
  const net::WebSocketMessage metadata = client.Receive(endpoint.connect_timeout);
  if (metadata.text) {
    throw Error(endpoint.url.text + ": the server sent an error instead of its metadata: " +
                metadata.payload.substr(0, metadata.payload.find('\n')));
  }
  net::Value value;
  try {
    value = net::Decode(
        {reinterpret_cast<const std::byte*>(metadata.payload.data()), metadata.payload.size()});
  } catch (const net::DecodeError& e) {
    throw Error(endpoint.url.text + ": the metadata frame is not MessagePack: " + e.what());
  }
  if (value.kind != net::Value::Kind::kMap) {
    throw Error(endpoint.url.text + ": the metadata frame is a " + std::string(value.KindName()) +
                "; expected a map");
  }
  client.Close(milliseconds(200));
  std::string keys;
  for (const auto& [k, unused] : value.entries) keys += (keys.empty() ? "" : ", ") + k;
  return "{" + keys + "}";
}

std::unique_ptr<Policy> CreateRemotePolicy(const PolicyContext& context) {
  if (context.remote == nullptr || context.remote->mapping == nullptr) {
    throw Error("the remote policy needs a server: --policy ws://HOST:PORT");
  }
  return std::make_unique<RemotePolicy>(context);
}

}  // namespace rsim::policies
