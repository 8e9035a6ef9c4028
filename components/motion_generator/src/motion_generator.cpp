#include "hyq/motion_generator/motion_generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyq/motion_generator/quintic.hpp"

namespace hyq::motion_generator {
namespace {

// The paper's mode of a phase (Fig. 3 names: "14" lifts LF and RH, so the stance is RF-LH).
hl::MotionMode paper_mode(PhaseKind k, hl::StancePair pair) {
  using MM = hl::MotionMode;
  const bool lifts14 = pair == hl::StancePair::RF_LH;
  switch (k) {
    case PhaseKind::FullStance:
      return MM::FullStance;
    case PhaseKind::LiftOff:
      return lifts14 ? MM::LiftOff14 : MM::LiftOff23;
    case PhaseKind::Balance:
      return MM::Balance;
    case PhaseKind::TouchDown:
      return lifts14 ? MM::TouchDown14 : MM::TouchDown23;
  }
  return MM::FullStance;
}

}  // namespace

const char* to_string(PhaseKind k) {
  switch (k) {
    case PhaseKind::FullStance:
      return "full_stance";
    case PhaseKind::LiftOff:
      return "lift_off";
    case PhaseKind::Balance:
      return "balance";
    case PhaseKind::TouchDown:
      return "touch_down";
  }
  return "?";
}

MotionGenerator::MotionGenerator(const hm::Model& model, std::vector<Phase> phases, const MotionParams& params)
    : model_(model), phases_(std::move(phases)), params_(params) {
  if (phases_.empty()) throw std::invalid_argument("the motion needs at least one phase");
  if (params_.preview_samples < 1 || params_.preview_samples > hl::kMaxPreviewSamples || !(params_.preview_dt_s > 0))
    throw std::invalid_argument("preview: 1 to 128 samples and a positive dt");
  bool lifted = false;
  for (std::size_t k = 0; k < phases_.size(); ++k) {
    const Phase& ph = phases_[k];
    const std::string where = "phase " + std::to_string(k) + " (" + to_string(ph.kind) + ")";
    if (!(ph.duration_s > 0)) throw std::invalid_argument(where + ": duration must be positive");
    for (std::size_t i = 1; i < ph.y_h.size(); ++i)
      if (!(ph.y_h[i].t_s > ph.y_h[i - 1].t_s))
        throw std::invalid_argument(where + ": y_h keypoint times must increase");
    if ((ph.kind == PhaseKind::Balance || ph.kind == PhaseKind::TouchDown) &&
        (!lifted || ph.pair != phases_[k - 1].pair))
      throw std::invalid_argument(where + ": must follow a lift-off (or balance) on the same pair");
    if (ph.kind == PhaseKind::LiftOff && lifted)
      throw std::invalid_argument(where + ": already lifted; touch down first");
    if (ph.kind == PhaseKind::LiftOff) lifted = true;
    if (ph.kind == PhaseKind::TouchDown) lifted = false;
    if (ph.kind == PhaseKind::FullStance && lifted) throw std::invalid_argument(where + ": touch down first");
  }
  out_.preview.dt = params_.preview_dt_s;
  out_.preview.count = params_.preview_samples;
}

double MotionGenerator::y_h_reference(const Phase& ph, double t) const {
  double v = 0.0;
  if (!ph.y_h.empty()) {
    if (t <= ph.y_h.front().t_s) {
      v = ph.y_h.front().value;
    } else if (t >= ph.y_h.back().t_s) {
      v = ph.y_h.back().value;
    } else {
      std::size_t i = 1;
      while (ph.y_h[i].t_s < t) ++i;
      const auto& a = ph.y_h[i - 1];
      const auto& b = ph.y_h[i];
      v = a.value + (b.value - a.value) * (t - a.t_s) / (b.t_s - a.t_s);
    }
  }
  if (ph.sine_amplitude != 0.0 && t > ph.sine_start_s && t < ph.sine_end_s)
    v += ph.sine_amplitude * std::sin(2.0 * M_PI * ph.sine_frequency_hz * (t - ph.sine_start_s));
  return v;
}

void MotionGenerator::enter(std::size_t k, double start_s, const MotionInput& in) {
  current_ = k;
  phase_start_ = start_s;
  const Phase& ph = phases_[k];
  out_.ik_failed = false;
  switch (ph.kind) {
    case PhaseKind::FullStance:
      break;
    case PhaseKind::LiftOff: {
      const hl::StanceLegs legs = hl::stance_legs(ph.pair);
      const auto line =
          hl::make_support_line(in.feet_world[hm::leg_index(legs.front)], in.feet_world[hm::leg_index(legs.hind)]);
      y_lift_ = hl::virtual_coordinates(line, ph.pair, in.q);
      y_m_from_ = y_lift_.tail<hl::kNumMotion>();
      y_m_to_ = y_m_from_;
      y_m_to_[hl::kMl] += ph.trunk_l_offset_m;
      const Eigen::Matrix3d R = hm::base_quaternion(in.q).normalized().toRotationMatrix();
      for (int j = 0; j < 2; ++j) {
        const hm::Leg leg = legs.swing[j];
        const Eigen::Vector3d q_leg = hm::joint_positions(in.q).segment<3>(3 * hm::leg_index(leg));
        const Eigen::Vector3d p = hm::leg_forward_kinematics(model_, leg, q_leg);
        const double side = p.y() >= 0 ? 1.0 : -1.0;
        // the lift is above the ground: a trunk lowered by the phase takes the
        // feet up with it in the base frame
        const Eigen::Vector3d target = p +
                                       R.transpose() * Eigen::Vector3d(0, 0, ph.swing_lift_m - ph.trunk_l_offset_m) +
                                       Eigen::Vector3d(0, side * ph.swing_spread_m, 0);
        const auto ik = hm::leg_inverse_kinematics(model_, leg, target, q_leg);
        if (ik.ok())
          y_m_to_.segment<3>(hl::kMswing + 3 * j) = ik.q;
        else
          out_.ik_failed = true;
      }
      break;
    }
    case PhaseKind::Balance:
      y_m_from_ = y_m_to_;
      break;
    case PhaseKind::TouchDown:
      y_m_from_ = y_m_to_;
      y_m_to_.segment<6>(hl::kMswing) = y_lift_.tail<6>();
      break;
  }
}

const MotionOutput& MotionGenerator::step(const MotionInput& in) {
  if (!started_) {
    started_ = true;
    enter(0, in.t_s, in);
  }
  // phases start on their nominal boundaries, whatever the step times
  while (in.t_s - phase_start_ >= phases_[current_].duration_s && current_ + 1 < phases_.size())
    enter(current_ + 1, phase_start_ + phases_[current_].duration_s, in);
  const Phase& ph = phases_[current_];
  const double t = in.t_s - phase_start_;
  out_.finished = current_ + 1 == phases_.size() && t >= ph.duration_s;
  out_.phase = static_cast<int>(current_);
  out_.kind = ph.kind;
  out_.pair = ph.pair;
  out_.balancing = ph.kind != PhaseKind::FullStance;
  out_.paper_mode = paper_mode(ph.kind, ph.pair);
  if (!out_.balancing) {
    out_.y_m_ref.setZero();
    out_.yd_m_ref.setZero();
    out_.ydd_m_ff.setZero();
    return out_;
  }
  double s, ds, dds;
  const bool moving = ph.kind == PhaseKind::LiftOff || ph.kind == PhaseKind::TouchDown;
  quintic(moving ? t / ph.duration_s : 1.0, s, ds, dds);
  const hl::MotionVector delta = y_m_to_ - y_m_from_;
  out_.y_m_ref = y_m_from_ + delta * s;
  out_.yd_m_ref = delta * (ds / ph.duration_s);
  out_.ydd_m_ff = delta * (dds / (ph.duration_s * ph.duration_s));
  // y_h: the latched value plus the balance phase's reference, previewed
  const double y_h0 = y_lift_[hl::kYh];
  out_.preview.dt = params_.preview_dt_s;
  out_.preview.count = params_.preview_samples;
  for (int i = 0; i < params_.preview_samples; ++i) {
    const double ti = std::min(t + i * params_.preview_dt_s, ph.duration_s);
    out_.preview.y_d[i] = y_h0 + (ph.kind == PhaseKind::Balance ? y_h_reference(ph, ti) : 0.0);
  }
  out_.y_h_ref = out_.preview.y_d[0];
  return out_;
}

}  // namespace hyq::motion_generator
