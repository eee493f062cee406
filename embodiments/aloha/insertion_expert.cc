// ALOHA insertion's expert: both arms grasp from above (right the peg, left the socket), lift and
// meet with the socket's mouth towards the peg; then the right arm's target comes from the measured
// poses, aligning the peg on the socket's axis and pressing it in past the pin.

#include <algorithm>
#include <cmath>

#include "embodiments/aloha/insertion_expert.h"

namespace rsim::embodiments::aloha {
namespace {

class InsertionExpert : public BimanualExpert {
 public:
  InsertionExpert(const policies::PolicyContext& context, const InsertionLayout& layout)
      : BimanualExpert(context, layout.expert_name, layout.sites),
        layout_(layout),
        peg_(Require(mjOBJ_BODY, "peg")),
        socket_(Require(mjOBJ_BODY, "socket")) {}

 private:
  static constexpr Vec3 kMeet = {0.0, 0.5, 0.15};
  static constexpr double kAlignDepth = -0.02;
  static constexpr double kLateralGain = 0.1;  // per control step
  static constexpr double kMaxBias = 0.01;     // m
  static constexpr double kMaxSpeed = 0.15;    // m/s of the corrected target

  void Plan(const mjData& data) override {
    Vec3 peg = policies::scripted::BodyPos(data, peg_);
    Vec3 socket = policies::scripted::BodyPos(data, socket_);
    if (layout_.rest_z) {
      peg[2] = layout_.rest_z->peg;
      socket[2] = layout_.rest_z->socket;
    }
    const Quat right_down = policies::scripted::QuatFromAxes({0, 0, -1}, {0, -1, 0});
    const Quat left_down = policies::scripted::QuatFromAxes({0, 0, -1}, {0, 1, 0});
    policies::scripted::Trajectory& right = arm(kRight).trajectory;
    policies::scripted::Trajectory& left = arm(kLeft).trajectory;
    const Vec3 peg_grasp = peg + layout_.peg_grasp;
    const Vec3 socket_grasp = socket + layout_.socket_grasp;
    const Vec3 above = {0, 0, 0.08};

    double t = 1.0;  // above the objects
    right.To(t, peg_grasp + above, right_down, kOpen);
    left.To(t, socket_grasp + above, left_down, kOpen);
    t += 0.6;  // down
    right.To(t, peg_grasp);
    left.To(t, socket_grasp);
    t += 0.4;  // close
    right.To(t, {}, {}, kClosed);
    left.To(t, {}, {}, kClosed);
    t += 0.1;
    right.To(t);
    left.To(t);
    t += 0.8;  // lift
    right.To(t, peg_grasp + Vec3{0, 0, 0.10});
    left.To(t, socket_grasp + Vec3{0, 0, 0.10});
    t += 1.1;  // meet: socket mouth towards the peg, 2 cm of air between them
    right.To(t, kMeet + Vec3{0.14, 0, 0});
    left.To(t, kMeet + Vec3{-0.06, 0, 0});
    t += 0.2;
    right.To(t);
    left.To(t);
    align_start_ = t;
    insert_start_ = t + 0.6;
    insert_end_ = insert_start_ + 1.4;
  }

  // From align_start_ on, the right site target comes from the measured poses: the peg centre's
  // goal on the socket axis, minus the peg's offset from the site (measured in the gripper frame
  // until the insertion starts, then frozen, so a peg held back by the pin does not drag the
  // target along with a slipping hand), plus an integral of the error across the axis only. The
  // target moves at a bounded speed; along the axis it presses at most kFinalDepth past the pin.
  void Correct(double time, const mjData& data) override {
    if (time < align_start_) return;
    BimanualArm& right = arm(kRight);
    if (!right.pos_override) {
      right.pos_override = right.trajectory.At(time).pos;
      lateral_bias_ = {0, 0, 0};
    }
    const Vec3 site = GraspPos(data, right.ik.site);
    const double* r = data.site_xmat + 9 * right.ik.site;
    const Vec3 peg = policies::scripted::BodyPos(data, peg_);
    if (time < insert_start_) {  // peg offset in the gripper frame: R^T (peg - site)
      const Vec3 d = peg - site;
      for (int i = 0; i < 3; ++i) peg_in_hand_[i] = r[i] * d[0] + r[3 + i] * d[1] + r[6 + i] * d[2];
    }
    Vec3 offset;
    for (int i = 0; i < 3; ++i) {
      offset[i] = r[3 * i] * peg_in_hand_[0] + r[3 * i + 1] * peg_in_hand_[1] +
                  r[3 * i + 2] * peg_in_hand_[2];
    }
    const double s = std::clamp((time - insert_start_) / (insert_end_ - insert_start_), 0.0, 1.0);
    const double depth = kAlignDepth + s * (layout_.final_depth - kAlignDepth);
    const Vec3 axis = policies::scripted::BodyAxisX(data, socket_);
    const Vec3 goal =
        policies::scripted::BodyPos(data, socket_) + (layout_.axis_offset - depth) * axis;
    const Vec3 error = goal - peg;
    lateral_bias_ =
        lateral_bias_ + kLateralGain * (error - policies::scripted::Dot(error, axis) * axis);
    if (const double n = policies::scripted::Norm(lateral_bias_); n > kMaxBias) {
      lateral_bias_ = (kMaxBias / n) * lateral_bias_;
    }
    const Vec3 desired = goal - offset + lateral_bias_;
    policies::scripted::MoveToward(*right.pos_override, desired, kMaxSpeed / control_hz());
  }

  InsertionLayout layout_;
  Vec3 lateral_bias_{};
  Vec3 peg_in_hand_{};
  int peg_, socket_;
  double align_start_ = 0, insert_start_ = 0, insert_end_ = 0;
};

}  // namespace

std::unique_ptr<policies::Policy> MakeInsertionExpert(const policies::PolicyContext& context,
                                                      const InsertionLayout& layout) {
  return std::make_unique<InsertionExpert>(context, layout);
}

namespace insertion {
// rsim's socket: 0.04 m from its centre to the mouth, the pin 5 cm in.
std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return MakeInsertionExpert(context, {.expert_name = "scripted_insertion",
                                       .sites = kRsimGripperSites,
                                       .peg_grasp = {0.03, 0, 0.008},
                                       .socket_grasp = {0, 0, 0.003},
                                       .axis_offset = 0.10,
                                       .final_depth = 0.055});
}
}  // namespace insertion

}  // namespace rsim::embodiments::aloha
