// hyq_model eval --json: the model's terms at a configuration as JSON.
#include "eval_json.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace hm = hyq::model;

namespace {

// A minimal JSON writer: numbers with all 17 digits, NaN/Inf as null.
std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream os;
  os << std::setprecision(17) << x;
  return os.str();
}
template <typename Derived>
std::string vec(const Eigen::MatrixBase<Derived>& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i));
  return s + "]";
}
template <typename Derived>
std::string mat(const Eigen::MatrixBase<Derived>& m) {
  std::string s = "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) s += (r ? ", " : "") + vec(m.row(r).transpose());
  return s + "]";
}
std::string str(const std::string& x) {
  std::string s = "\"";
  for (char c : x) {
    if (c == '"' || c == '\\') s += '\\';
    s += c;
  }
  return s + "\"";
}

}  // namespace

void print_eval_json(const hm::Model& model, const std::string& path, const hm::ConfigVector& q,
                     const hm::TangentVector& v, const hm::Data& data, const Eigen::Vector3d& L_base) {
  const hm::SE3& base = data.oMi[0];
  std::ostringstream o;
  o << "{\n";
  o << "  \"urdf\": " << str(path) << ",\n";
  o << "  \"conventions\": "
    << str("q = [p_world(3), quaternion w x y z (4), 12 joints]; v = [base linear "
           "velocity (base frame), base angular velocity (base frame), 12 joint rates]; "
           "matrices row-major as arrays of rows")
    << ",\n";
  o << "  \"q\": " << vec(q) << ",\n";
  o << "  \"v\": " << vec(v) << ",\n";
  o << "  \"mass\": " << num(model.total_mass()) << ",\n";
  o << "  \"base\": {\"position\": " << vec(base.p) << ", \"rpy\": " << vec(hm::rotation_to_rpy(base.R))
    << ", \"quaternion_wxyz\": " << vec(q.segment<4>(3)) << ", \"rotation\": " << mat(base.R) << "},\n";
  o << "  \"feet\": {\n";
  for (hm::Leg leg : hm::kAllLegs) {
    const int k = hm::leg_index(leg);
    const hm::SE3& F = data.oMf[static_cast<size_t>(model.foot_frame(leg))];
    o << "    " << str(hm::leg_name(leg)) << ": {\"position_world\": " << vec(F.p)
      << ", \"rotation_world\": " << mat(F.R) << ", \"position_base\": " << vec(data.foot_pos_base[k])
      << ", \"velocity_world\": " << vec(data.foot_vel_world[k])
      << ", \"jacobian_world\": " << mat(data.J_foot_world[k]) << ", \"jacobian_base\": " << mat(data.J_foot_base[k])
      << ", \"jdot_v_world\": " << vec(data.foot_Jdot_v_world[k]) << "}" << (k + 1 < hm::kNumLegs ? "," : "") << "\n";
  }
  o << "  },\n";
  o << "  \"com\": {\"position\": " << vec(data.com) << ", \"velocity\": " << vec(data.com_vel)
    << ", \"jacobian\": " << mat(data.J_com) << "},\n";
  o << "  \"H\": " << mat(data.M) << ",\n";
  o << "  \"bias\": " << vec(data.nle) << ",\n";
  o << "  \"gravity\": " << vec(data.g) << ",\n";
  o << "  \"linear_momentum\": " << vec(data.h_world.lin) << ",\n";
  o << "  \"angular_momentum_base_origin\": " << vec(L_base) << "\n";
  o << "}\n";
  std::fputs(o.str().c_str(), stdout);
}
