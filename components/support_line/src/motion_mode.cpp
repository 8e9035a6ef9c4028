#include "hyq/support_line/motion_mode.hpp"

namespace hyq::support_line {

const char* short_name(MotionMode mode) {
  switch (mode) {
    case MotionMode::FullStance:
      return "FS";
    case MotionMode::LiftOff14:
      return "LO14";
    case MotionMode::MoveAlongLine23:
      return "MAL23";
    case MotionMode::LineIntersection14:
      return "LI14";
    case MotionMode::TouchDown14:
      return "TD14";
    case MotionMode::LiftOff23:
      return "LO23";
    case MotionMode::MoveAlongLine14:
      return "MAL14";
    case MotionMode::LineIntersection23:
      return "LI23";
    case MotionMode::TouchDown23:
      return "TD23";
    case MotionMode::Balance:
      return "BAL";
  }
  return "unknown";
}

bool motion_mode_from_value(int value, MotionMode& mode) {
  if (value < 0 || value >= kNumMotionModes) return false;
  mode = static_cast<MotionMode>(value);
  return true;
}

}  // namespace hyq::support_line
