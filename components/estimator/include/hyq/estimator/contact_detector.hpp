#pragma once
// Foot contact from the estimated ground reaction force.
//
// The leg rows of the floating-base dynamics M qdd + h = tau + J_c^T f read,
// with the leg's base-frame foot Jacobian J (3x3) and the force f_b of the
// ground on the foot in base axes,  M_leg qdd + h_leg = tau_leg + J^T f_b.
// Ignoring qdd:  f_b = -J^-T (tau_leg - h_leg).  The measured tau is the torque
// actually applied (feedforward included), h comes from the model's
// non_linear_effects at the estimated state.
#include <Eigen/Core>

#include <array>

#include "hyq/model/types.hpp"

namespace hyq::estimator {

/// Ground reaction force on the foot, in the axes of the Jacobian (base),
/// from the leg's 3x3 Jacobian, measured torques and bias torques (the leg rows
/// of h). A damped inverse ((J J^T + lambda^2 I)^-1 J) keeps it bounded near a
/// singular leg; lambda in m. No allocation.
Eigen::Vector3d estimate_foot_force(const Eigen::Matrix3d& leg_jacobian, const Eigen::Vector3d& tau_leg,
                                    const Eigen::Vector3d& bias_leg, double damping);

/// Per-foot hysteresis on the normal force: on above on_n, off below off_n.
class ContactDetector {
 public:
  ContactDetector(double on_n, double off_n) : on_n_(on_n), off_n_(off_n) {}
  /// Every foot out of contact.
  void reset() { contact_.fill(false); }
  /// First sample: no history, a foot is in contact iff its force is above on_n.
  void initialise(const std::array<double, model::kNumLegs>& normal_force_n);
  /// One sample: returns the new contact states.
  const model::StanceSet& update(const std::array<double, model::kNumLegs>& normal_force_n);
  const model::StanceSet& contact() const { return contact_; }

 private:
  double on_n_, off_n_;
  model::StanceSet contact_{false, false, false, false};
};

}  // namespace hyq::estimator
