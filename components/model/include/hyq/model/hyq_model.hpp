#pragma once
// Umbrella header of the HyQ rigid-body model library (hyq_model).
#include "hyq/model/configuration.hpp"
#include "hyq/model/data.hpp"
#include "hyq/model/dynamics.hpp"
#include "hyq/model/gravity_compensation.hpp"
#include "hyq/model/kinematics.hpp"
#include "hyq/model/leg_ik.hpp"
#include "hyq/model/model.hpp"
#include "hyq/model/spatial.hpp"
#include "hyq/model/types.hpp"
