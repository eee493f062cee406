#include "eval/render_command.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/cli.h"
#include "manifest/field_reader.h"
#include "manifest/robot_description.h"
#include "sim/egl_context.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::eval {

int RenderStillCommand(const Workspace& ws, const RenderStillOptions& options, std::ostream& out) {
  std::string task_name = options.task;
  if (task_name.empty()) {
    for (const auto& entry : sim::BuiltinTasks()) {
      if (entry.embodiment == options.embodiment) {
        task_name = entry.name;
        break;
      }
    }
  }
  sim::FindTask(options.embodiment, task_name);  // throws with the choices
  const sim::TaskSpec spec =
      sim::LoadTaskSpec(ws.scenes_dir() / options.embodiment / task_name / "task.yaml");
  const manifest::LoadedRobot robot = manifest::LoadRobot(spec.robot_file);
  const sim::ModelPtr model = sim::LoadModel(spec.scene_xml, ws.scenes_dir() / options.embodiment);
  if (robot.robot.cameras.empty()) throw Error("robot '" + robot.robot.name + "' has no camera");
  const manifest::CameraDescription* camera = options.camera.empty()
                                                  ? &robot.robot.cameras.front()
                                                  : robot.robot.FindCamera(options.camera);
  if (camera == nullptr) {
    std::vector<std::string> names;
    for (const auto& c : robot.robot.cameras) names.push_back(c.name);
    Diagnostic d;
    d.file = "--camera";
    d.what = "no camera '" + options.camera + "' on " + robot.robot.name;
    d.expected = "one of " + manifest::JoinChoices(names);
    throw InputError({d});
  }
  const auto task = sim::FindTask(options.embodiment, task_name).create(spec, *model);
  sim::DataPtr data(mj_makeData(model.get()));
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

}  // namespace rsim::eval
