#pragma once
// The motion generator's state machine (paper Fig. 3), first part: FullStance
// -> LiftOff (a diagonal pair) -> Balance -> TouchDown -> FullStance ...,
// played from a list of phases. It gives the balancer the references of the
// motion coordinates y_m (trunk s, l, pitch, yaw and the swing-leg joints,
// hyq/support_line/types.hpp) and the y_h reference with its preview window.
//  - LiftOff: on entry the motion coordinates of the measured posture are
//    latched (the chart of hyq/support_line/chart.hpp); the swing
//    feet rise by `swing_lift_m` (plus `swing_spread_m` outwards) along a
//    quintic over the phase; the trunk holds its latched coordinates, y_h its
//    latched value.
//  - Balance: everything held; y_h follows the phase's reference (keypoints,
//    linear in between, plus an optional sine), relative to the latched y_h.
//  - TouchDown: the swing joints return to their lift-off values (the feet
//    to where they stood).
// Plain library: no DDS, no clock (time is an input); step() does not allocate.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "hyq/model/hyq_model.hpp"
#include "hyq/support_line/chart.hpp"
#include "hyq/support_line/motion_mode.hpp"
#include "hyq/support_line/types.hpp"

namespace hyq::motion_generator {

namespace hl = hyq::support_line;
namespace hm = hyq::model;

enum class PhaseKind { FullStance, LiftOff, Balance, TouchDown };
const char* to_string(PhaseKind k);

struct YhKeypoint {
  double t_s = 0.0;    ///< phase time
  double value = 0.0;  ///< rad, relative to the y_h latched at lift-off
};

struct Phase {
  PhaseKind kind = PhaseKind::FullStance;
  hl::StancePair pair = hl::StancePair::RF_LH;  ///< stance pair (LiftOff, Balance, TouchDown)
  double duration_s = 1.0;
  double swing_lift_m = 0.10;     ///< LiftOff: swing feet rise (world z)
  double swing_spread_m = 0.0;    ///< LiftOff: and move outwards (away from the body's sagittal plane)
  double trunk_l_offset_m = 0.0;  ///< LiftOff: change of the virtual leg length (trunk height) over the phase
  std::vector<YhKeypoint> y_h;    ///< Balance: reference keypoints (empty: hold)
  double sine_amplitude = 0.0, sine_frequency_hz = 0.0, sine_start_s = 0.0, sine_end_s = 0.0;
};

struct MotionParams {
  double preview_dt_s = 0.008;
  int preview_samples = 128;
};

struct MotionInput {
  double t_s = 0.0;                                                ///< robot time
  hm::ConfigVector q;                                              ///< estimated base pose + measured joints
  std::array<Eigen::Vector3d, 4> feet_world = hm::zero_per_leg();  ///< estimated
};

struct MotionOutput {
  PhaseKind kind = PhaseKind::FullStance;
  int phase = 0;
  bool finished = false;   ///< past the last phase (its last output is held)
  bool balancing = false;  ///< a stance pair is commanded
  hl::StancePair pair = hl::StancePair::RF_LH;
  hl::MotionMode paper_mode = hl::MotionMode::FullStance;  ///< the paper's Fig. 3 name
  hl::PreviewWindow preview;
  hl::MotionVector y_m_ref = hl::MotionVector::Zero(), yd_m_ref = hl::MotionVector::Zero(),
                   ydd_m_ff = hl::MotionVector::Zero();
  double y_h_ref = 0.0;  ///< y_d now
  bool ik_failed = false;
};

class MotionGenerator {
 public:
  // Throws std::invalid_argument for an empty or inconsistent phase list.
  MotionGenerator(const hm::Model& model, std::vector<Phase> phases, const MotionParams& params);
  const MotionOutput& step(const MotionInput& in);
  const std::vector<Phase>& phases() const { return phases_; }
  double y_h_reference(const Phase& ph, double phase_t) const;

 private:
  void enter(std::size_t k, double start_s, const MotionInput& in);
  const hm::Model& model_;
  std::vector<Phase> phases_;
  MotionParams params_;
  std::size_t current_ = 0;
  bool started_ = false;
  double phase_start_ = 0.0;
  // latched at the entry of the lift-off (kept through balance and touch-down)
  hl::VirtualVector y_lift_ = hl::VirtualVector::Zero();
  hl::MotionVector y_m_from_ = hl::MotionVector::Zero(), y_m_to_ = hl::MotionVector::Zero();
  MotionOutput out_;
};

}  // namespace hyq::motion_generator
