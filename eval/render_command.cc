#include "eval/render_command.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/strings.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "manifest/robot_description.h"
#include "sim/egl_context.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::eval {

int RenderStillCommand(const Workspace& ws, const RenderStillOptions& options, std::ostream& out,
                       std::ostream& /*err*/) {
  std::string task_name = options.task;
  const embodiments::Embodiment& embodiment = ws.embodiments().Find(options.embodiment);
  if (task_name.empty() && !embodiment.tasks.empty()) task_name = embodiment.tasks.front().name;
  const embodiments::TaskRegistration& registered =
      ws.embodiments().FindTask(options.embodiment, task_name);
  const std::filesystem::path folder = ws.EmbodimentDir(options.embodiment);
  const sim::TaskSpec spec = sim::LoadTaskSpec(folder / task_name / "task.yaml");
  const manifest::LoadedRobot robot = manifest::LoadRobot(spec.robot_file);
  const sim::ModelPtr model = sim::LoadTaskModel(spec, folder);
  if (robot.robot.cameras.empty()) throw Error("robot '" + robot.robot.name + "' has no camera");
  const manifest::CameraDescription* camera = options.camera.empty()
                                                  ? &robot.robot.cameras.front()
                                                  : robot.robot.FindCamera(options.camera);
  if (camera == nullptr) {
    std::vector<std::string> names;
    for (const auto& c : robot.robot.cameras) names.push_back(c.name);
    ThrowUnknownChoice("--camera", "no camera '" + options.camera + "' on " + robot.robot.name,
                       options.camera, names);
  }
  const auto task = registered.create(spec, *model);
  sim::DataPtr data(mj_makeData(model.get()));
  task->ResetModel(*model, options.seed);  // the model is this command's own
  task->Reset(*model, *data, options.seed);

  const sim::RendererChoice choice = options.renderer == "gpu"   ? sim::RendererChoice::kGpu
                                     : options.renderer == "cpu" ? sim::RendererChoice::kCpu
                                                                 : sim::RendererChoice::kAuto;
  auto context = sim::EglContext::Create(choice);
  const int width = options.width.value_or(static_cast<int>(camera->width));
  const int height = options.height.value_or(static_cast<int>(camera->height));
  sim::Renderer renderer(*model, {.width = width,
                                  .height = height,
                                  .shadows = options.shadows,
                                  .msaa_samples = options.msaa_samples});
  std::vector<std::uint8_t> rgb(renderer.frame_bytes());
  const int id = mj_name2id(model.get(), mjOBJ_CAMERA, camera->mjcf_name().c_str());
  renderer.Render(*data, id, rgb);
  cv::Mat image(height, width, CV_8UC3, rgb.data());
  cv::Mat bgr;
  cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(options.out, bgr)) throw Error("cannot write " + options.out);
  out << "wrote " << options.out << " (" << options.embodiment << "/" << task_name << ", camera "
      << camera->name << ", " << width << "x" << height << ", " << context->gl_renderer() << ")\n";
  return kExitOk;
}

void AddRenderFlags(CLI::App& c, RenderStillOptions& o) {
  c.add_option("--embodiment", o.embodiment, "Embodiment")->required();
  c.add_option("--task", o.task, "Task (default: the embodiment's first)");
  c.add_option("--camera", o.camera, "Robot camera (default: the first)");
  c.add_option("--seed", o.seed, "Episode seed of the reset")->capture_default_str();
  c.add_option("--width", o.width, "Width (default: the camera's)");
  c.add_option("--height", o.height, "Height (default: the camera's)");
  c.add_option("--out", o.out, "PNG file to write")->required();
  AddRendererOption(c, o.renderer);
}

}  // namespace rsim::eval
