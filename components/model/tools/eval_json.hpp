#pragma once
#include <Eigen/Core>
#include <string>

#include "hyq/model/hyq_model.hpp"

/// Prints the terms `data` holds at (q, v) (after compute_all_terms and
/// update_frame_placements) as one JSON object on standard output.
void print_eval_json(const hyq::model::Model& model, const std::string& path, const hyq::model::ConfigVector& q,
                     const hyq::model::TangentVector& v, const hyq::model::Data& data, const Eigen::Vector3d& L_base);
