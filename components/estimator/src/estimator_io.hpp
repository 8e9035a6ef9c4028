#pragma once
// hyq_estimator's configuration and messages: config/estimator.yaml into the
// estimator's parameters, a joint state and IMU pair into its input, its
// output into hyq/estimator/base_state.
#include <hyq/msgs/BaseState.h>
#include <hyq/msgs/Imu.h>
#include <hyq/msgs/JointState.h>

#include "hyq/estimator/estimator.hpp"
#include "hyq/runtime/config.hpp"

namespace hyq::estimator::io {

EstimatorParams read_params(const hyq::runtime::Config& cfg);
void fill_input(const hyq::msg::JointState& js, const hyq::msg::Imu& imu, EstimatorInput& in);
void fill_base_state(const EstimatorOutput& e, hyq::msg::BaseState& out);

}  // namespace hyq::estimator::io
