#include "eval/bench_remote.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "core/error.h"
#include "eval/session.h"
#include "net/loopback_server.h"
#include "net/msgpack_numpy.h"
#include "nn/npy.h"

namespace rsim::eval::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The observation export_act.py saved beside the model, as a rendered frame: the float CHW
// image in [0, 1] back to uint8 HWC, the state as doubles.
struct SampleObservation {
  std::vector<double> state;
  std::vector<std::uint8_t> rgb;
  std::vector<policies::ImageView> images;
  policies::Observation observation;
};

std::unique_ptr<SampleObservation> LoadSample(const fs::path& test_io) {
  auto sample = std::make_unique<SampleObservation>();
  const nn::Tensor state = nn::ReadNpy(test_io / "observation.state.npy");
  const nn::Tensor image = nn::ReadNpy(test_io / "observation.images.top.npy");
  if (image.rank() != 4 || image.dim(1) != 3) {
    throw Error("bench: " + (test_io / "observation.images.top.npy").string() +
                " is not a [1, 3, H, W] image");
  }
  const float* s = state.data<float>();
  sample->state.assign(s, s + state.shape().back());
  const int height = static_cast<int>(image.dim(2)), width = static_cast<int>(image.dim(3));
  const std::size_t plane = static_cast<std::size_t>(height) * width;
  const float* chw = image.data<float>();
  sample->rgb.resize(plane * 3);
  for (std::size_t p = 0; p < plane; ++p) {
    for (std::size_t c = 0; c < 3; ++c) {
      const long value = std::lround(255.0 * chw[c * plane + p]);
      sample->rgb[p * 3 + c] = static_cast<std::uint8_t>(std::clamp(value, 0L, 255L));
    }
  }
  sample->images.push_back({"observation.images.top", width, height, sample->rgb});
  sample->observation.state = sample->state;
  sample->observation.images = sample->images;
  return sample;
}

// The reply a server sends for `chunk`: {"actions": float32 [rows, dim]}, as openpi's do.
std::string ReplyFor(const policies::ActionChunk& chunk) {
  std::vector<float> values(chunk.values.begin(), chunk.values.end());
  net::MessageWriter w;
  w.BeginMap(1);
  w.Key("actions");
  const std::int64_t shape[] = {chunk.rows, chunk.dim};
  w.Array("<f4", shape, std::as_bytes(std::span<const float>(values)));
  return w.Take();
}

}  // namespace

RemoteComparison CompareRemote(const Workspace& ws, const Sizes& sizes, std::ostream& out) {
  RemoteComparison result;
  const fs::path skill = ws.root / "rskills" / "act-aloha";
  for (const fs::path& file : {skill / "act.onnx", skill / "test_io" / "observation.state.npy",
                               skill / "test_io" / "observation.images.top.npy"}) {
    if (!fs::exists(file)) {
      result.note = file.string() + " does not exist: not measured";
      return result;
    }
  }
  const std::unique_ptr<SampleObservation> sample = LoadSample(skill / "test_io");
  SessionOptions so;
  so.skill = "act-aloha";
  const std::unique_ptr<Session> local_session = Session::Open(ws, so);
  const std::unique_ptr<policies::Policy> local = local_session->CreatePolicy();
  policies::ActionChunk local_chunk;
  local->Reset(0);
  local->Act(sample->observation, local_chunk);

  const std::string reply = ReplyFor(local_chunk);
  std::atomic<std::size_t> request_bytes{0};  // written on the server's thread
  net::LoopbackPolicyServer server([&](std::span<const std::byte> request) {
    request_bytes = request.size();
    (void)net::Decode(request);  // a real server reads the observation before it answers
    return reply;
  });
  so.policy = server.url();
  so.policy_mapping = "rsim";
  const std::unique_ptr<Session> remote_session = Session::Open(ws, so);
  std::unique_ptr<policies::Policy> remote = remote_session->CreatePolicy();
  policies::ActionChunk remote_chunk;
  remote->Reset(0);
  remote->Act(sample->observation, remote_chunk);
  for (std::size_t i = 0; i < local_chunk.values.size(); ++i) {
    if (remote_chunk.values.size() != local_chunk.values.size() ||
        remote_chunk.values[i] != static_cast<float>(local_chunk.values[i])) {
      throw Error("bench: the served chunk differs from the in-process one");
    }
  }

  auto time_calls = [&](policies::Policy& policy, policies::ActionChunk& chunk) {
    for (int i = 0; i < 3; ++i) policy.Act(sample->observation, chunk);
    std::vector<double> ms;
    for (int c = 0; c < sizes.onnx_calls; ++c) {
      const auto start = Clock::now();
      policy.Act(sample->observation, chunk);
      ms.push_back(1000.0 * SecondsSince(start));
    }
    return Median(ms);
  };
  std::vector<double> local_ms, remote_ms, ratios;
  for (int r = 0; r < sizes.repeats; ++r) {
    double a = 0, b = 0;
    if (r % 2 == 0) {
      a = time_calls(*local, local_chunk);
      b = time_calls(*remote, remote_chunk);
    } else {
      b = time_calls(*remote, remote_chunk);
      a = time_calls(*local, local_chunk);
    }
    local_ms.push_back(a);
    remote_ms.push_back(b);
    ratios.push_back((a + b) / a);
    out << "  remote repeat " << r + 1 << "/" << sizes.repeats << ": in-process call " << a
        << " ms, loopback round trip " << b << " ms\n";
  }
  remote.reset();  // closes its connection, so the server's thread can finish
  result.overhead_ms = Median(remote_ms);
  result.ratio = Median(ratios);
  result.note =
      "ms per policy call that serving adds: the round trip of act-aloha's observation (the "
      "`rsim` mapping, " +
      std::to_string(request_bytes.load()) +
      " bytes) over openpi's protocol on loopback to an in-process server that decodes it and "
      "replies with the [50, 14] float32 chunk at once; the ratio is (in-process call + that "
      "round trip) over the in-process call; per repeat the median of " +
      std::to_string(sizes.onnx_calls) + " calls each; lower is better";
  result.raw = {
      {"request_bytes", request_bytes.load()},    {"reply_bytes", reply.size()},
      {"calls_per_repeat", sizes.onnx_calls},     {"in_process_ms_per_call", local_ms},
      {"round_trip_ms_per_call", remote_ms},      {"in_process_median_ms", Median(local_ms)},
      {"round_trip_median_ms", Median(remote_ms)}};
  return result;
}

}  // namespace rsim::eval::bench
