// hyq_model: inspect the HyQ rigid-body model from the command line.
//   hyq_model [--urdf PATH] info
//   hyq_model [--urdf PATH] eval --q Q0..Q17 [--qd QD0..QD17] [--json]
//   hyq_model [--urdf PATH] ik --base X Y Z ROLL PITCH YAW --feet LF_XYZ RF_XYZ LH_XYZ RH_XYZ
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "eval_json.hpp"
#include "hyq/model/hyq_model.hpp"

namespace hm = hyq::model;

namespace {

std::string default_urdf() {
  const std::string local = "config/robot/hyq.urdf";
  std::error_code ec;
  if (std::filesystem::exists(local, ec)) return local;
  return HYQ_DEFAULT_URDF;
}

void print_info(const hm::Model& model, const std::string& path) {
  hm::Data data(model);
  hm::ConfigVector q =
      hm::make_configuration(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), hm::home_joint_positions());
  hm::compute_center_of_mass(model, data, q);
  std::printf("model: %s (%s)\n", model.name().c_str(), path.c_str());
  std::printf("bodies: %d, joints: %d, nq: %d, nv: %d\n", model.num_bodies(), hm::kNumJoints, hm::kNq, hm::kNv);
  std::printf("mass: %.4f kg\n", model.total_mass());
  std::printf("home posture (base at the origin, level; joints lf_haa lf_hfe lf_kfe rf_* lh_* rh_*):\n  ");
  for (int j = 0; j < hm::kNumJoints; ++j) std::printf("%s%.2f", j ? " " : "", q[hm::q_index_of_joint(j)]);
  std::printf("\n");
  std::printf("CoM (base frame) [m]: %+.5f %+.5f %+.5f\n", data.com.x(), data.com.y(), data.com.z());
  std::printf("feet (base frame) [m]:\n");
  for (hm::Leg leg : hm::kAllLegs) {
    const Eigen::Vector3d& p = data.foot_pos_base[hm::leg_index(leg)];
    std::printf("  %s: %+.5f %+.5f %+.5f\n", hm::leg_name(leg), p.x(), p.y(), p.z());
  }
}

void print_eval(const hm::Model& model, const std::string& path, const hm::ConfigVector& q, const hm::TangentVector& v,
                bool json) {
  hm::Data data(model);
  hm::compute_all_terms(model, data, q, v);
  hm::update_frame_placements(model, data);
  const hm::SE3& base = data.oMi[0];
  const Eigen::Vector3d L_base = hm::momentum_about_point(data, base.p).angular;
  if (!json) {
    std::printf("base position [m]: %+.6f %+.6f %+.6f\n", base.p.x(), base.p.y(), base.p.z());
    const Eigen::Vector3d rpy = hm::rotation_to_rpy(base.R);
    std::printf("base rpy [rad]: %+.6f %+.6f %+.6f\n", rpy.x(), rpy.y(), rpy.z());
    std::printf("CoM (world) [m]: %+.6f %+.6f %+.6f\n", data.com.x(), data.com.y(), data.com.z());
    for (hm::Leg leg : hm::kAllLegs) {
      const Eigen::Vector3d& p = data.foot_pos_world[hm::leg_index(leg)];
      std::printf("foot %s (world) [m]: %+.6f %+.6f %+.6f\n", hm::leg_name(leg), p.x(), p.y(), p.z());
    }
    std::printf("angular momentum about the base origin (world axes): %+.6f %+.6f %+.6f\n", L_base.x(), L_base.y(),
                L_base.z());
    std::printf("(use --json for H, the bias vector and the Jacobians)\n");
    return;
  }
  print_eval_json(model, path, q, v, data, L_base);
}

// Joint angles that put the four feet (sphere centres, world) where asked
// with the base at the given pose; one line per leg, then the 12 angles as a
// YAML list (a posture's q in config/robot/postures.yaml). Exit 1 if a foot is
// out of reach or a joint out of its limits.
int print_ik(const hm::Model& model, const std::vector<double>& base, const std::vector<double>& feet) {
  const Eigen::Vector3d p(base[0], base[1], base[2]);
  const Eigen::Matrix3d R = hm::rpy_to_rotation(Eigen::Vector3d(base[3], base[4], base[5]));
  hm::JointVector q = hm::home_joint_positions();
  bool ok = true;
  for (int f = 0; f < 4; ++f) {
    const auto leg = static_cast<hm::Leg>(f);
    const Eigen::Vector3d foot_world(feet[3 * f], feet[3 * f + 1], feet[3 * f + 2]);
    const Eigen::Vector3d foot_base = R.transpose() * (foot_world - p);
    const hm::LegIkResult r = hm::leg_inverse_kinematics(model, leg, foot_base, q.segment<3>(3 * f));
    q.segment<3>(3 * f) = r.q;
    std::printf("%s: %s  q = [%.4f, %.4f, %.4f]\n", hm::leg_name(leg),
                r.ok() ? "ok" : hm::describe(model, leg, r).c_str(), r.q[0], r.q[1], r.q[2]);
    ok = ok && r.ok();
  }
  std::printf("q: [");
  for (int i = 0; i < 12; ++i) std::printf("%s%.4f", i ? ", " : "", q[i]);
  std::printf("]\n");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"HyQ rigid-body model: mass, CoM, feet, dynamics terms from the URDF"};
  std::string urdf;
  app.add_option("--urdf", urdf, "URDF file (default: config/robot/hyq.urdf if present, else " HYQ_DEFAULT_URDF ")");
  app.require_subcommand(1);
  CLI::App* info = app.add_subcommand("info", "mass, CoM and feet positions in the home posture");
  CLI::App* eval = app.add_subcommand("eval", "kinematics and dynamics terms at a configuration");
  std::vector<double> qv, qdv;
  bool json = false;
  eval->add_option("--q", qv,
                   "18 numbers: base position x y z [m] (world), base roll pitch yaw [rad] (URDF convention "
                   "R = Rz(yaw) Ry(pitch) Rx(roll)), 12 joint angles [rad] lf_haa lf_hfe lf_kfe rf_* lh_* rh_*")
      ->expected(18)
      ->required();
  eval->add_option("--qd", qdv,
                   "18 numbers: base linear velocity [m/s] and angular velocity [rad/s], both in the BASE frame, "
                   "then 12 joint rates [rad/s] (default: zero)")
      ->expected(18);
  eval->add_flag("--json", json,
                 "print JSON: base and feet poses, CoM, H, bias vector C(q,v)v+g, foot Jacobians, "
                 "angular momentum about the base origin (world axes)");
  CLI::App* ik = app.add_subcommand("ik", "joint angles putting the feet at world positions, for a base pose");
  std::vector<double> ik_base, ik_feet;
  ik->add_option("--base", ik_base, "6 numbers: base position x y z [m], roll pitch yaw [rad]")
      ->expected(6)
      ->required();
  ik->add_option("--feet", ik_feet, "12 numbers: foot sphere centres lf, rf, lh, rh (x y z each, world, m)")
      ->expected(12)
      ->required();
  CLI11_PARSE(app, argc, argv);

  if (urdf.empty()) urdf = default_urdf();
  try {
    const hm::Model model = hm::Model::from_urdf_file(urdf);
    if (*info) {
      print_info(model, urdf);
    } else if (*eval) {
      hm::RpyConfigVector x;
      for (int i = 0; i < 18; ++i) x[i] = qv[static_cast<size_t>(i)];
      hm::TangentVector v = hm::TangentVector::Zero();
      if (!qdv.empty())
        for (int i = 0; i < 18; ++i) v[i] = qdv[static_cast<size_t>(i)];
      if (!x.allFinite() || !v.allFinite()) {
        std::fprintf(stderr, "hyq_model: error: --q/--qd must be finite numbers\n");
        return 2;
      }
      print_eval(model, urdf, hm::configuration_from_rpy(x), v, json);
    } else if (*ik) {
      return print_ik(model, ik_base, ik_feet);
    }
  } catch (const hm::ModelError& e) {
    std::fprintf(stderr, "hyq_model: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
