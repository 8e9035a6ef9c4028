#pragma once
// The walk's modes as the paper's Fig. 3 names them, the values of
// hyq/motion/command's `mode` (idl/MotionCommand.idl, MOTION_*; the message
// conversions check each value against the IDL constant at compile time).
// "14" lifts LF and RH, so its stance pair is RF-LH; "23" the other way round.
#include <cstdint>

#include "hyq/support_line/types.hpp"

namespace hyq::support_line {

enum class MotionMode : std::uint8_t {
  FullStance = 0,
  LiftOff14 = 1,
  MoveAlongLine23 = 2,  ///< on the 23 legs (RF-LH), the 14 legs lifted
  LineIntersection14 = 3,
  TouchDown14 = 4,
  LiftOff23 = 5,
  MoveAlongLine14 = 6,
  LineIntersection23 = 7,
  TouchDown23 = 8,
  Balance = 9,  ///< balancing on a pair outside the walk's sequence
};
inline constexpr int kNumMotionModes = 10;

/// The eight modes of the walk's sequence, LO14 ... TD23 (not FS, not BAL).
constexpr bool in_walk_sequence(MotionMode m) { return m >= MotionMode::LiftOff14 && m <= MotionMode::TouchDown23; }
constexpr bool is_touch_down(MotionMode m) { return m == MotionMode::TouchDown14 || m == MotionMode::TouchDown23; }
/// Moving along the line or towards the line intersection: no swing foot may touch.
constexpr bool is_moving(MotionMode m) {
  return m == MotionMode::MoveAlongLine23 || m == MotionMode::LineIntersection14 || m == MotionMode::MoveAlongLine14 ||
         m == MotionMode::LineIntersection23;
}
/// The stance pair of a mode of the walk's sequence: RF-LH while the 14 legs are lifted.
constexpr StancePair stance_pair(MotionMode m) {
  return m <= MotionMode::TouchDown14 ? StancePair::RF_LH : StancePair::LF_RH;
}

/// "FS", "LO14", "MAL23", "LI14", "TD14", "LO23", "MAL14", "LI23", "TD23", "BAL";
/// "unknown" for a value outside the enumeration.
const char* short_name(MotionMode mode);
/// The mode of a raw `mode` value; false (mode untouched) outside the enumeration.
bool motion_mode_from_value(int value, MotionMode& mode);

}  // namespace hyq::support_line
