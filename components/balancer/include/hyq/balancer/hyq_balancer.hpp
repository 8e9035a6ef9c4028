#pragma once
// Umbrella header of the balancer algorithm library (hyq_balancer).
#include "hyq/balancer/balance_solve.hpp"
#include "hyq/balancer/balancer.hpp"
#include "hyq/balancer/gains.hpp"
#include "hyq/balancer/kinematic_mapping.hpp"
#include "hyq/balancer/preview_filter.hpp"
#include "hyq/balancer/types.hpp"
#include "hyq/balancer/virtual_dynamics.hpp"
#include "hyq/balancer/virtual_states.hpp"
