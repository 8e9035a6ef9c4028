#pragma once
// The support line and its virtual coordinates (paper §IV): the vocabulary the
// balancer, the motion generator and the metrics share. Sizes, index
// conventions and sign conventions.
//
// Stance pair: RF-LH (legs 1, 2; the paper's "23") or LF-RH (legs 0, 3;
// "14"). Stance foot 1 is the FRONT foot (RF or LF), foot 2 the HIND foot.
//
// Support line (world): a = unit(f1 - f2), from the hind to the front stance
// foot; n = unit(e_z x a), horizontal across the line (to the robot's left when
// a points forward); z_v = a x n (up when the line is level). vbase = (a, n,
// z_v) at the pivot = midpoint of the two stance feet.
//
// Every virtual angle (y_p, y_h, y_p + y_h) and the angular momentum L are
// positive for a right-handed rotation about a: with a forward, positive = the
// top of the robot moves to its right (towards -n). d = n . (CoM - pivot) is
// positive with the CoM on the left; L_dot = -m g d.
//
// Virtual coordinates y (13), the columns of G_j (hyq/balancer/kinematic_mapping.hpp):
//   0      y_0    fictitious prismatic joint across the line (along n), feet move with it
//   1      y_p    pivot: rigid rotation of the whole robot about the support line (passive)
//   2      y_h    hip: virtual torso (trunk + swing legs) about the axis || a through the trunk origin
//   3..12  y_m    motion coordinates (actuated, from the motion generator):
//            3  s      trunk origin along the line (a), from the pivot          [m]
//            4  l      virtual leg length: distance trunk origin - line         [m]
//            5  pitch  trunk rotation about its axis perpendicular to the line  [rad]
//            6  yaw    trunk rotation about its own z axis                      [rad]
//            7..12     swing-leg joints (haa, hfe, kfe), swing legs in leg order
// Stance joints are not coordinates: they follow from the fixed stance feet.
#include <Eigen/Core>

#include <array>

#include "hyq/model/types.hpp"

namespace hyq::support_line {

namespace model = hyq::model;

enum class StancePair : int {
  RF_LH = 0,  ///< stance RF (front) and LH (hind); swing LF, RH. Paper "23".
  LF_RH = 1,  ///< stance LF (front) and RH (hind); swing RF, LH. Paper "14".
};

struct StanceLegs {
  model::Leg front, hind;           ///< stance feet 1 and 2
  std::array<model::Leg, 2> swing;  ///< in leg order
};
StanceLegs stance_legs(StancePair pair);
model::StanceSet stance_set(StancePair pair);
const char* to_string(StancePair pair);

inline constexpr int kNumVirtual = 13;
inline constexpr int kNumMotion = 10;
inline constexpr int kY0 = 0;  ///< fictitious prismatic joint
inline constexpr int kYp = 1;  ///< pivot
inline constexpr int kYh = 2;  ///< hip
inline constexpr int kYm = 3;  ///< first motion coordinate
/// Indices within y_m.
inline constexpr int kMs = 0, kMl = 1, kMpitch = 2, kMyaw = 3, kMswing = 4;

using VirtualVector = Eigen::Matrix<double, kNumVirtual, 1>;
using VirtualMatrix = Eigen::Matrix<double, kNumVirtual, kNumVirtual>;
using VirtualRow = Eigen::Matrix<double, 1, kNumVirtual>;
using MotionVector = Eigen::Matrix<double, kNumMotion, 1>;
/// G_j: virtual velocities -> robot generalized velocities v (18).
using MappingMatrix = Eigen::Matrix<double, model::kNv, kNumVirtual>;

inline constexpr int kMaxPreviewSamples = 128;

/// Samples of the desired hip angle y_d at t_k = t_now + k dt, k = 0..count-1
/// (the motion generator's preview, the balancer's input; docs/balance_controller.md §3).
struct PreviewWindow {
  std::array<double, kMaxPreviewSamples> y_d{};
  int count = 0;      ///< 1..kMaxPreviewSamples (1: no preview, y_c = y_d[0])
  double dt = 0.004;  ///< [s] > 0
};

}  // namespace hyq::support_line
