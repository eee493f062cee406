// Soak: many rendered episodes in one process must not leak memory or file descriptors.
// 200 short episodes of the scripted ALOHA transfer-cube skill on one worker, rendering the `top`
// camera at 160x120 every control step. RSS is sampled after episode 20 (once the allocators
// and the GL driver have warmed up) and at the end. RSIM_SOAK_EPISODES overrides the count
// (e.g. 1000 for a by-hand run; docs/reliability.md).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <span>
#include <string>
#include <vector>

#include "eval/session.h"
#include "eval/workspace.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

constexpr int kWarmupEpisodes = 20;
constexpr double kMaxGrowthMiB = 5.0;

double ResidentMiB() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
}

int OpenFds() {
  int count = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++count;
  return count;
}

int Episodes() {
  const char* env = std::getenv("RSIM_SOAK_EPISODES");
  const int n = env == nullptr ? 200 : std::atoi(env);
  return n > kWarmupEpisodes ? n : 200;
}

// Renders one camera after every step, as a video recorder would.
class CameraRecorder : public StepObserver {
 public:
  CameraRecorder(sim::Renderer& renderer, int camera)
      : renderer_(renderer), camera_(camera), frame_(renderer.frame_bytes()) {}
  void OnReset(const mjData& data) override { Render(data); }
  void OnStep(int, const mjData& data, double) override { Render(data); }
  int frames = 0;

 private:
  void Render(const mjData& data) {
    renderer_.Render(data, camera_, frame_);
    ++frames;
  }
  sim::Renderer& renderer_;
  int camera_;
  std::vector<std::uint8_t> frame_;
};

TEST(SoakTest, RenderedEpisodesDoNotLeak) {
  const Workspace ws{.root = RSIM_SOURCE_DIR};
  const auto session = Session::Open(ws, {.skill = "scripted-aloha-transfer-cube",
                                          .embodiment = "aloha",
                                          .task = "transfer_cube",
                                          .width = 160,
                                          .height = 120,
                                          .max_steps = 20});
  ASSERT_EQ(session->render().width, 160);
  Worker worker(*session, /*need_renderer=*/true);
  ASSERT_NE(worker.frames(), nullptr);
  const manifest::CameraDescription* top = session->robot().robot.FindCamera("top");
  ASSERT_NE(top, nullptr);
  const int camera = mj_name2id(&session->model(), mjOBJ_CAMERA, top->mjcf_name().c_str());
  ASSERT_GE(camera, 0);
  CameraRecorder recorder(worker.frames()->renderer(), camera);

  const int episodes = Episodes();
  double rss_warm = 0;
  int fds_warm = 0;
  for (int i = 1; i <= episodes; ++i) {
    const EpisodeResult result = worker.Run(static_cast<std::uint64_t>(1000 + i), &recorder);
    ASSERT_EQ(result.steps, 20) << "episode " << i;
    if (i == kWarmupEpisodes) {
      rss_warm = ResidentMiB();
      fds_warm = OpenFds();
    }
    if (i == kWarmupEpisodes || i % 100 == 0 || i == episodes) {
      std::cout << "[soak] episode " << i << ": RSS " << ResidentMiB() << " MiB, " << OpenFds()
                << " open fds\n";
    }
  }
  const double rss_end = ResidentMiB();
  EXPECT_EQ(recorder.frames, episodes * 21);
  EXPECT_LT(rss_end - rss_warm, kMaxGrowthMiB)
      << "RSS grew from " << rss_warm << " MiB after episode " << kWarmupEpisodes << " to "
      << rss_end << " MiB after episode " << episodes;
  EXPECT_LE(OpenFds(), fds_warm) << "file descriptors leaked";
  ::testing::Test::RecordProperty("rss_warm_mib", std::to_string(rss_warm));
  ::testing::Test::RecordProperty("rss_end_mib", std::to_string(rss_end));
}

}  // namespace
}  // namespace rsim::eval
