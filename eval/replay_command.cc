#include "eval/replay_command.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <map>

#include "core/error.h"
#include "core/strings.h"
#include "eval/action_schedule.h"
#include "eval/cli.h"
#include "eval/session.h"
#include "nn/npy.h"
#include "nn/tensor.h"

namespace rsim::eval {
namespace {

// A [T, width] sequence as doubles, row-major.
std::vector<double> ReadRows(const std::string& file, std::int64_t width, std::int64_t* steps) {
  const nn::Tensor t = nn::ReadNpy(file);
  if (t.rank() != 2 || t.dim(1) != width ||
      (t.dtype() != nn::DType::kFloat32 && t.dtype() != nn::DType::kFloat64)) {
    std::string shape;
    for (const auto d : t.shape()) shape += (shape.empty() ? "" : ", ") + std::to_string(d);
    ThrowInputError("--state " + file, "not a state sequence",
                    "float32 or float64 [T, " + std::to_string(width) + "]", {},
                    std::string(nn::DTypeName(t.dtype())) + "[" + shape + "]");
  }
  *steps = t.dim(0);
  std::vector<double> rows(static_cast<std::size_t>(t.size()));
  if (t.dtype() == nn::DType::kFloat32) {
    const auto v = t.values<float>();
    std::copy(v.begin(), v.end(), rows.begin());
  } else {
    const auto v = t.values<double>();
    std::copy(v.begin(), v.end(), rows.begin());
  }
  return rows;
}

}  // namespace

int ReplayCommand(const Workspace& ws, const ReplayOptions& o, std::ostream& out, std::ostream&) {
  const std::unique_ptr<Session> session =
      Session::Open(ws, {.skill = o.skill, .embodiment = o.embodiment});
  // Only policies that observe what was recorded: a scripted expert reads the simulator.
  const std::vector<std::string> observing = {"onnx", "onnx_diffusion", "remote", "hold", "zero"};
  if (std::find(observing.begin(), observing.end(), session->policy().name) == observing.end()) {
    ThrowInputError("--skill", "the policy reads the simulator, which a replay does not have",
                    "a policy that observes only state and images: " + JoinChoices(observing), {},
                    session->policy().name);
  }
  const std::size_t dim = session->actions().dim();
  std::int64_t steps = 0;
  const std::vector<double> states = ReadRows(o.state, static_cast<std::int64_t>(dim), &steps);

  // One image sequence per camera the policy observes, at the size the session renders.
  std::map<std::string, nn::Tensor> sequences;
  for (const std::string& spec : o.images) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos) {
      ThrowInputError("--image", "malformed value", "KEY=FILE.npy", {}, spec);
    }
    sequences[spec.substr(0, eq)] = nn::ReadNpy(spec.substr(eq + 1));
  }
  const int width = session->render().width, height = session->render().height;
  std::vector<std::string> keys;
  for (const Camera& camera : session->cameras()) {
    keys.push_back(camera.feature_key);
    const auto it = sequences.find(camera.feature_key);
    if (it == sequences.end()) {
      ThrowInputError("--image", "no sequence for a camera the policy observes",
                      "--image " + camera.feature_key + "=FILE.npy");
    }
    const nn::Tensor& t = it->second;
    if (t.dtype() != nn::DType::kUInt8 || t.rank() != 4 || t.dim(0) != steps ||
        t.dim(1) != height || t.dim(2) != width || t.dim(3) != 3) {
      ThrowInputError("--image " + camera.feature_key, "not an image sequence the skill observes",
                      "uint8 [" + std::to_string(steps) + ", " + std::to_string(height) + ", " +
                          std::to_string(width) + ", 3] (T as --state, the render size)");
    }
  }
  for (const auto& [key, t] : sequences) {
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      ThrowUnknownChoice("--image", "not a camera the policy observes", key, keys);
    }
  }

  const std::unique_ptr<policies::Policy> policy = session->CreatePolicy();
  policy->Reset(0);
  ActionSchedule schedule(session->rollout().chunks);
  std::vector<double> action(dim);
  std::vector<policies::ImageView> images(keys.size());
  nn::Tensor result(nn::DType::kFloat64, {steps, static_cast<std::int64_t>(dim)});
  const std::size_t frame = static_cast<std::size_t>(width) * height * 3;
  int calls = 0;
  for (std::int64_t t = 0; t < steps; ++t) {
    for (std::size_t c = 0; c < keys.size(); ++c) {
      const auto pixels = sequences.at(keys[c]).values<std::uint8_t>();
      images[c] = {keys[c], width, height,
                   pixels.subspan(static_cast<std::size_t>(t) * frame, frame)};
    }
    const policies::Observation obs{static_cast<int>(t),
                                    std::span<const double>(states).subspan(t * dim, dim), images};
    if (!schedule.Next(action)) {
      policy->Act(obs, schedule.chunk());
      ++calls;
      const policies::ActionChunk& chunk = schedule.chunk();
      if (chunk.rows < 1 || chunk.dim != static_cast<int>(dim)) {
        throw Error("rsim replay: step " + std::to_string(t) + ": the policy returned a chunk of " +
                    std::to_string(chunk.rows) + " x " + std::to_string(chunk.dim) +
                    "; expected rows >= 1 x " + std::to_string(dim));
      }
      schedule.Accept(static_cast<int>(t), action);
    } else if (policy->ObservesEveryStep()) {
      policy->Observe(obs);  // as the runner does between calls
    }
    std::copy(action.begin(), action.end(), result.data<double>() + t * dim);
  }
  nn::WriteNpy(o.out, result);
  out << "replayed " << steps << " steps (" << calls << " policy calls) -> " << o.out << '\n';
  return kExitOk;
}

void AddReplayFlags(CLI::App& c, ReplayOptions& o) {
  c.add_option("--skill", o.skill, "Skill name under rskills/, folder or rskill.yaml")->required();
  c.add_option("--embodiment", o.embodiment, "Embodiment (default: the skill's)");
  c.add_option("--state", o.state, "STATE.npy: float [T, state dim], in action units")->required();
  c.add_option("--image", o.images, "KEY=FILE.npy: uint8 [T, H, W, 3] per camera the policy sees");
  c.add_option("--out", o.out, "ACTIONS.npy to write: float64 [T, action dim]")->required();
}

}  // namespace rsim::eval
