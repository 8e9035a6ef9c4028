#pragma once
// Shared by the motion generator's tests: namespace aliases and the HyQ model
// of config/robot/hyq.urdf, loaded once.
#include "hyq/model/hyq_model.hpp"

namespace mg = hyq::motion_generator;
namespace hl = hyq::support_line;
namespace hm = hyq::model;

inline const hm::Model& model() {
  static const hm::Model m = hm::Model::from_urdf_file(HYQ_TEST_URDF);
  return m;
}
