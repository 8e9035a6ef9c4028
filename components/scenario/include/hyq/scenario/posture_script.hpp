#pragma once
// A scripted whole-body posture for the joint impedance: the trunk moves over
// feet that stay where they stood (or are lifted by a given offset), as an
// engineer drives HyQ to excite a state estimator or to calibrate. Keyframes
// give the trunk pose and the foot offsets in the stance frame (the base
// frame of the nominal posture, feet fixed in it); between keyframes the
// motion is a quintic blend (zero velocity and acceleration at each
// keyframe), and sine sways can be added on top. Joint targets come from the
// leg IK, their rates from the blend's derivative, the feedforward from the
// model's gravity compensation over the keyframe's stance feet.
// Plain library: no DDS, no clock; evaluate() does not allocate.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

#include "hyq/model/hyq_model.hpp"

namespace hyq::scenario {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct PostureKeyframe {
  double t_s = 0.0;                   ///< reached at this time
  Vector6d trunk = Vector6d::Zero();  ///< x, y, z (m), roll, pitch, yaw (rad), stance frame
  std::array<Eigen::Vector3d, 4> foot_offset = model::zero_per_leg();  ///< per foot (lf, rf, lh, rh), stance frame, m
  model::StanceSet stance{true, true, true, true};  ///< feet that carry the weight from this keyframe on
};

struct PostureSway {
  double start_s = 0.0, end_s = 0.0;
  Vector6d amplitude = Vector6d::Zero();  ///< same axes as PostureKeyframe::trunk
  double frequency_hz = 0.5;
  double ramp_s = 1.0;  ///< amplitude fades in and out over this time
};

struct PostureSample {
  model::JointVector q_des = model::JointVector::Zero();
  model::JointVector qd_des = model::JointVector::Zero();
  model::JointVector tau_ff = model::JointVector::Zero();
  model::StanceSet stance{true, true, true, true};
  Vector6d trunk = Vector6d::Zero();
  bool ok = false;  ///< false: IK failed (q_des then holds the last good targets)
  int failed_leg = -1;
};

class PostureScript {
 public:
  // q_nominal: the joint posture that defines the stance frame (feet fixed).
  // Throws std::invalid_argument for unordered keyframes or an unreachable
  // keyframe (checked at every keyframe and at the sway extremes).
  PostureScript(const model::Model& model, const model::JointVector& q_nominal, std::vector<PostureKeyframe> keyframes,
                std::vector<PostureSway> sways = {});

  // Targets at script time t (s). Before the first keyframe the first is
  // held; after the last, the last.
  const PostureSample& evaluate(double t);

  // Trunk pose (6) and foot offsets at t, without IK.
  Vector6d trunk_at(double t) const;
  Eigen::Vector3d foot_offset_at(int foot, double t) const;
  double duration() const { return keyframes_.empty() ? 0.0 : keyframes_.back().t_s; }
  const std::array<Eigen::Vector3d, 4>& nominal_feet() const { return feet_nominal_; }

 private:
  bool joints_at(double t, model::JointVector& q, int& failed_leg) const;
  std::size_t segment(double t) const;

  const model::Model& model_;
  model::Data data_;
  std::vector<PostureKeyframe> keyframes_;
  std::vector<PostureSway> sways_;
  model::JointVector q_nominal_;
  std::array<Eigen::Vector3d, 4> feet_nominal_ = model::zero_per_leg();  ///< stance frame
  model::GravityCompensation gc_;
  PostureSample sample_;
};

}  // namespace hyq::scenario
