#pragma once

// Owning handles for MuJoCo objects: no raw owners anywhere in rsim.

#include <memory>

#include <mujoco/mujoco.h>

namespace rsim::sim {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

}  // namespace rsim::sim
