#include "sim/physics_fingerprint.h"

#include <cstddef>

#include <mujoco/mujoco.h>

#include "core/digest.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"

namespace rsim::sim {
namespace {

// Contacts, friction, a free joint, hinges, position actuators with limits and a sensor: the
// parts of the pipeline every rsim scene goes through.
constexpr char kProbeXml[] = R"(
<mujoco model="rsim physics fingerprint probe">
  <option timestep="0.002" integrator="implicitfast"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1" friction="0.9 0.01 0.001"/>
    <body name="box" pos="0.1 0 0.3" euler="10 20 30">
      <freejoint/>
      <geom type="box" size="0.05 0.04 0.03" mass="0.2"/>
    </body>
    <body name="capsule" pos="-0.1 0.05 0.2" euler="80 0 0">
      <freejoint/>
      <geom type="capsule" size="0.02 0.05" mass="0.1"/>
    </body>
    <body name="upper" pos="0 0.3 0.4">
      <joint name="shoulder" type="hinge" axis="0 1 0" range="-2 2" damping="0.5"/>
      <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.02"/>
      <body name="lower" pos="0.2 0 0">
        <joint name="elbow" type="hinge" axis="0 1 0" range="-2 2" damping="0.5"/>
        <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.02"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position joint="shoulder" kp="20" ctrlrange="-1.5 1.5"/>
    <position joint="elbow" kp="10" ctrlrange="-1.5 1.5"/>
  </actuator>
  <sensor>
    <framepos objtype="body" objname="box"/>
  </sensor>
</mujoco>
)";

constexpr int kSteps = 300;

}  // namespace

std::string PhysicsFingerprint() {
  ModelPtr model = LoadModelFromString(kProbeXml);
  DataPtr data(mj_makeData(model.get()));
  Fnv1a64 hash;
  for (int step = 0; step < kSteps; ++step) {
    // A triangle wave in exact binary fractions: the same doubles everywhere.
    const int phase = step % 100;
    data->ctrl[0] = (phase < 50 ? phase : 100 - phase) / 32.0 - 0.75;
    data->ctrl[1] = (phase < 50 ? 50 - phase : phase - 50) / 64.0;
    mj_step(model.get(), data.get());
    hash.Add(data->qpos, static_cast<std::size_t>(model->nq));
    hash.Add(data->qvel, static_cast<std::size_t>(model->nv));
    hash.Add(&data->ncon, 1);
  }
  hash.Add(data->sensordata, static_cast<std::size_t>(model->nsensordata));
  return Hex64(hash.value());
}

}  // namespace rsim::sim
