#include "hyq/scenario/posture_script.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hyq::scenario {
namespace {

// Quintic blend: s(0) = 0, s(1) = 1, zero first and second derivatives at both ends.
double blend(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

}  // namespace

PostureScript::PostureScript(const model::Model& model, const model::JointVector& q_nominal,
                             std::vector<PostureKeyframe> keyframes, std::vector<PostureSway> sways)
    : model_(model), data_(model), keyframes_(std::move(keyframes)), sways_(std::move(sways)), q_nominal_(q_nominal) {
  if (keyframes_.empty()) keyframes_.push_back(PostureKeyframe{});
  for (std::size_t k = 1; k < keyframes_.size(); ++k)
    if (!(keyframes_[k].t_s > keyframes_[k - 1].t_s))
      throw std::invalid_argument("keyframe " + std::to_string(k) + ": times must increase");
  for (const auto& s : sways_)
    if (!(s.end_s > s.start_s) || !(s.frequency_hz > 0) || s.ramp_s < 0)
      throw std::invalid_argument("sway: needs end_s > start_s, frequency_hz > 0, ramp_s >= 0");

  // The stance frame: the nominal posture's base frame, feet where it puts them.
  model::forward_kinematics(
      model_, data_, model::make_configuration(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), q_nominal_));
  model::update_frame_placements(model_, data_);
  for (int f = 0; f < 4; ++f) feet_nominal_[f] = data_.foot_pos_base[f];

  // Every instant of the script must be reachable: checked once here, so a
  // bad script stops at start, not in the middle of a run.
  double end = duration();
  for (const auto& s : sways_) end = std::max(end, s.end_s);
  model::JointVector q;
  for (double t = keyframes_.front().t_s; t <= end + 1e-9; t += 0.005) {
    int leg = -1;
    if (!joints_at(t, q, leg)) {
      std::ostringstream os;
      os << "the " << model::leg_name(static_cast<model::Leg>(leg)) << " leg cannot reach its foot at t = " << t
         << " s (inverse kinematics)";
      throw std::invalid_argument(os.str());
    }
  }
  sample_.q_des = q_nominal_;
}

std::size_t PostureScript::segment(double t) const {
  // index k of the keyframe that starts the segment containing t
  std::size_t k = 0;
  while (k + 1 < keyframes_.size() && t >= keyframes_[k + 1].t_s) ++k;
  return k;
}

Vector6d PostureScript::trunk_at(double t) const {
  Vector6d x;
  const std::size_t k = segment(t);
  if (t <= keyframes_.front().t_s || k + 1 >= keyframes_.size()) {
    x = (t <= keyframes_.front().t_s ? keyframes_.front() : keyframes_[k]).trunk;
  } else {
    const auto& a = keyframes_[k];
    const auto& b = keyframes_[k + 1];
    x = a.trunk + (b.trunk - a.trunk) * blend((t - a.t_s) / (b.t_s - a.t_s));
  }
  for (const auto& s : sways_) {
    if (t <= s.start_s || t >= s.end_s) continue;
    const double ramp = s.ramp_s > 0 ? std::min({1.0, (t - s.start_s) / s.ramp_s, (s.end_s - t) / s.ramp_s}) : 1.0;
    x += s.amplitude * (blend(ramp) * std::sin(2.0 * M_PI * s.frequency_hz * (t - s.start_s)));
  }
  return x;
}

Eigen::Vector3d PostureScript::foot_offset_at(int foot, double t) const {
  const std::size_t k = segment(t);
  if (t <= keyframes_.front().t_s) return keyframes_.front().foot_offset[foot];
  if (k + 1 >= keyframes_.size()) return keyframes_[k].foot_offset[foot];
  const auto& a = keyframes_[k];
  const auto& b = keyframes_[k + 1];
  return a.foot_offset[foot] + (b.foot_offset[foot] - a.foot_offset[foot]) * blend((t - a.t_s) / (b.t_s - a.t_s));
}

bool PostureScript::joints_at(double t, model::JointVector& q, int& failed_leg) const {
  const Vector6d x = trunk_at(t);
  const Eigen::Matrix3d R = model::rpy_to_rotation(x.tail<3>());
  for (int f = 0; f < 4; ++f) {
    const Eigen::Vector3d foot_base = R.transpose() * (feet_nominal_[f] + foot_offset_at(f, t) - x.head<3>());
    const auto leg = static_cast<model::Leg>(f);
    const auto ik = model::leg_inverse_kinematics(model_, leg, foot_base, q_nominal_.segment<3>(3 * f));
    if (!ik.ok()) {
      failed_leg = f;
      return false;
    }
    q.segment<3>(3 * f) = ik.q;
  }
  return true;
}

const PostureSample& PostureScript::evaluate(double t) {
  model::JointVector q, q_plus, q_minus;
  int leg = -1;
  sample_.ok = joints_at(t, q, leg);
  sample_.failed_leg = leg;
  if (!sample_.ok) return sample_;  // the last good targets stay
  // rates: central difference of the (smooth) IK map
  constexpr double h = 1e-4;
  int unused = -1;
  if (joints_at(t + h, q_plus, unused) && joints_at(t - h, q_minus, unused))
    sample_.qd_des = (q_plus - q_minus) / (2 * h);
  else
    sample_.qd_des.setZero();
  sample_.q_des = q;
  sample_.trunk = trunk_at(t);

  // a foot carries weight only between keyframes that both say so: it stops
  // at the start of its lift and starts again once it is down
  const std::size_t k = segment(t);
  for (int f = 0; f < 4; ++f)
    sample_.stance[f] = keyframes_[k].stance[f] &&
                        (k + 1 >= keyframes_.size() || t < keyframes_.front().t_s || keyframes_[k + 1].stance[f]);
  const Eigen::Matrix3d R = model::rpy_to_rotation(sample_.trunk.tail<3>());
  model::compute_gravity_compensation(
      model_, data_, model::make_configuration(sample_.trunk.head<3>(), Eigen::Quaterniond(R), q), sample_.stance, gc_);
  sample_.tau_ff = gc_.tau;
  return sample_;
}

}  // namespace hyq::scenario
