#include "hyq/support_line/types.hpp"

namespace hyq::support_line {

StanceLegs stance_legs(StancePair pair) {
  using model::Leg;
  if (pair == StancePair::RF_LH) return {Leg::RF, Leg::LH, {Leg::LF, Leg::RH}};
  return {Leg::LF, Leg::RH, {Leg::RF, Leg::LH}};
}

model::StanceSet stance_set(StancePair pair) {
  const StanceLegs s = stance_legs(pair);
  model::StanceSet set{false, false, false, false};
  set[static_cast<size_t>(model::leg_index(s.front))] = true;
  set[static_cast<size_t>(model::leg_index(s.hind))] = true;
  return set;
}

const char* to_string(StancePair pair) { return pair == StancePair::RF_LH ? "RF_LH" : "LF_RH"; }

}  // namespace hyq::support_line
