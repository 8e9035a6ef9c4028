#include "hyq/balancer/types.hpp"

namespace hyq::balancer {

StanceLegs stanceLegs(StancePair pair) {
  using model::Leg;
  if (pair == StancePair::RF_LH) return {Leg::RF, Leg::LH, {Leg::LF, Leg::RH}};
  return {Leg::LF, Leg::RH, {Leg::RF, Leg::LH}};
}

model::StanceSet stanceSet(StancePair pair) {
  const StanceLegs s = stanceLegs(pair);
  model::StanceSet set{false, false, false, false};
  set[static_cast<size_t>(model::legIndex(s.front))] = true;
  set[static_cast<size_t>(model::legIndex(s.hind))] = true;
  return set;
}

const char* toString(StancePair pair) { return pair == StancePair::RF_LH ? "RF_LH" : "LF_RH"; }

}  // namespace hyq::balancer
