// Four-term gains (docs/balance_controller.md §2), preview filter (docs/balance_controller.md §3), and the whole loop
// on the linear 2-DoF plant of docs/balance_controller.md §1.
#include <complex>

#include "test_util.hpp"

namespace {

using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

struct Plant {
  double mass = 80.0, g = 9.81, T_c2 = 0.0625, G_v = 0.05;
  double Y1() const { return 1.0 / (mass * g * T_c2 * G_v); }
  double Y2() const { return -1.0 / (mass * g * G_v); }
};

/// Closed-loop matrix of x = [L, L_dot, L_ddot, y_h] with u = four-term law (y_c = 0).
Mat4 closed_loop(const hb::FourTermGains& k, double Y1, double Y2) {
  Mat4 A = Mat4::Zero();
  A(0, 1) = 1.0;
  A(1, 2) = 1.0;
  A.row(2) << k.k_L, k.k_D, k.k_DD, k.k_q;
  A(3, 0) = Y1;
  A(3, 2) = Y2;
  return A;
}

Vec4 plant_rate(const Vec4& x, double u, const Plant& p) { return Vec4(x[1], x[2], u, p.Y1() * x[0] + p.Y2() * x[2]); }

/// RK4 of the plant with the four-term law; y_c(t) given.
template <typename YC>
std::vector<Vec4> simulate(const Plant& p, double pole, Vec4 x, double T, double dt, const YC& y_c) {
  const hb::FourTermGains k = hb::four_term_gains(pole, p.T_c2, p.Y1());
  std::vector<Vec4> traj;
  const int n = static_cast<int>(std::round(T / dt));
  for (int i = 0; i <= n; ++i) {
    traj.push_back(x);
    const double t = i * dt;
    const double yc = y_c(t);  // held over the step (controller rate = dt)
    const auto f = [&](const Vec4& s) { return plant_rate(s, hb::balance_law(k, s[0], s[1], s[2], s[3], yc), p); };
    const Vec4 k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2), k4 = f(x + dt * k3);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return traj;
}

}  // namespace

TEST(FourTermGains, CharacteristicPolynomialHasAllPolesAtMinusP) {
  for (const Plant& p : {Plant{}, Plant{90.0, 9.81, 0.05, -0.02}, Plant{40.0, 9.81, 0.1, 0.3}}) {
    for (double pole : {2.0, 6.0, 15.0}) {
      const hb::FourTermGains k = hb::four_term_gains(pole, p.T_c2, p.Y1());
      EXPECT_DOUBLE_EQ(k.k_DD, -4 * pole);
      EXPECT_DOUBLE_EQ(k.k_L, -4 * pole * pole * pole);
      const Mat4 A = closed_loop(k, p.Y1(), p.Y2());
      // det(sI - A) = (s + p)^4 at several s.
      for (double s : {-3.0, -0.5, 0.0, 1.0, 7.0, 20.0}) {
        const double det = (s * Mat4::Identity() - A).determinant();
        const double ref = std::pow(s + pole, 4);
        EXPECT_NEAR(det, ref, 1e-9 * (1 + std::abs(ref)));
      }
      // Eigenvalues near -p (a fourfold root: sensitive, hence the loose tolerance).
      const Eigen::Vector4cd ev = A.eigenvalues();
      for (int i = 0; i < 4; ++i) EXPECT_LT(std::abs(ev[i] + pole), 1e-3 * pole) << ev.transpose();
    }
  }
}

TEST(FourTermGains, GeneralPolynomialPlacesDistinctPoles) {
  const Plant p;
  const double r[4] = {-2.0, -3.5, -5.0, -8.0};
  // (s - r0)(s - r1)(s - r2)(s - r3)
  const double a3 = -(r[0] + r[1] + r[2] + r[3]);
  const double a2 = r[0] * r[1] + r[0] * r[2] + r[0] * r[3] + r[1] * r[2] + r[1] * r[3] + r[2] * r[3];
  const double a1 = -(r[0] * r[1] * r[2] + r[0] * r[1] * r[3] + r[0] * r[2] * r[3] + r[1] * r[2] * r[3]);
  const double a0 = r[0] * r[1] * r[2] * r[3];
  const hb::FourTermGains k = hb::four_term_gains_from_polynomial(a3, a2, a1, a0, p.T_c2, p.Y1());
  Eigen::Vector4cd ev = closed_loop(k, p.Y1(), p.Y2()).eigenvalues();
  std::vector<double> re;
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(ev[i].imag(), 0.0, 1e-8);
    re.push_back(ev[i].real());
  }
  std::sort(re.begin(), re.end());
  EXPECT_NEAR(re[0], -8.0, 1e-8);
  EXPECT_NEAR(re[1], -5.0, 1e-8);
  EXPECT_NEAR(re[2], -3.5, 1e-8);
  EXPECT_NEAR(re[3], -2.0, 1e-8);
}

TEST(LinearPlantLoop, RegulatesAnInitialLean) {
  // At rest leaning 0.02 rad: d = h sin(0.02), h = g T_c^2 (point mass), L_dot = -m g d.
  const Plant p;
  const double h = p.g * p.T_c2;
  const Vec4 x0(0.0, -p.mass * p.g * h * std::sin(0.02), 0.0, 0.0);
  const double pole = 3.0 / std::sqrt(p.T_c2);
  const auto traj = simulate(p, pole, x0, 5.0, 0.001, [](double) { return 0.0; });
  EXPECT_LT(traj.back().norm(), 1e-6 * x0.norm());
  // A bounded transient.
  double worst = 0.0;
  for (const Vec4& x : traj) worst = std::max(worst, std::abs(x[1]));
  EXPECT_LT(worst, 5.0 * std::abs(x0[1]));
}

TEST(LinearPlantLoop, StepWithoutPreviewGoesTheWrongWayFirst) {
  const Plant p;
  const double pole = 3.0 / std::sqrt(p.T_c2);
  const auto traj = simulate(p, pole, Vec4::Zero(), 6.0, 0.001, [](double t) { return t >= 1.0 ? 0.1 : 0.0; });
  double lo = 0.0;
  for (const Vec4& x : traj) lo = std::min(lo, x[3]);
  EXPECT_LT(lo, -0.005);                   // non-minimum phase (zero at +1/T_c)
  EXPECT_NEAR(traj.back()[3], 0.1, 1e-6);  // unit DC gain
  EXPECT_NEAR(traj.back()[0], 0.0, 1e-6);
}

TEST(LinearPlantLoop, StepWithPreviewLeansInAnticipation) {
  // With the preview the hip follows a0 (1 + T_c s) / P(s) of the step: no
  // wrong-way motion, the hip starts at the step, the CoM (L_dot = -m g d)
  // moves before it. The step enters the window 0.5 s after the start.
  const Plant p;
  const double T_c = std::sqrt(p.T_c2), pole = 3.0 / T_c;
  const double dt = 0.001;
  hb::PreviewWindow w;
  w.count = hb::kMaxPreviewSamples;
  w.dt = 0.012;  // horizon 1.536 s = 6 T_c
  const double t_step = 0.5 + w.count * w.dt;
  const auto y_c = [&](double t) {
    for (int k = 0; k < w.count; ++k) w.y_d[k] = (t + k * w.dt >= t_step) ? 0.1 : 0.0;
    return hb::preview_filter(w, T_c);
  };
  const auto traj = simulate(p, pole, Vec4::Zero(), t_step + 4.0, dt, y_c);
  double lo = 0.0, hi = 0.0;
  for (const Vec4& x : traj) {
    lo = std::min(lo, x[3]);
    hi = std::max(hi, x[3]);
  }
  EXPECT_GT(lo, -0.1 * 0.005);                                            // e^-6 of the NMP undershoot at most
  EXPECT_LT(std::abs(traj[static_cast<size_t>(t_step / dt)][3]), 0.002);  // the hip waits for the step
  const double L_dot_before = traj[static_cast<size_t>((t_step - 0.2) / dt)][1];
  EXPECT_GT(std::abs(L_dot_before), 0.2);  // but the CoM has moved (|d| > 0.25 mm)
  EXPECT_LT(hi, 0.1 * 1.2);                // overshoot of (1 + T_c s) / (1 + s/p)^4 at p T_c = 3: 16 %
  EXPECT_NEAR(traj.back()[3], 0.1, 1e-5);
  std::printf("[ info ] preview step: min %.5f max %.5f, L_dot 0.2 s before %.3f\n", lo, hi, L_dot_before);
}

TEST(PreviewFilter, StepResponseIsExponential) {
  const double T_c = 0.25;
  hb::PreviewWindow w;
  w.count = hb::kMaxPreviewSamples;
  w.dt = 0.02;  // horizon 2.56 s >> T_c
  for (int K : {0, 1, 5, 20, 60}) {
    for (int k = 0; k < w.count; ++k) w.y_d[k] = k >= K ? 1.0 : 0.0;
    EXPECT_NEAR(hb::preview_filter(w, T_c), std::exp(-K * w.dt / T_c), 1e-12);
  }
  // A step between samples: within the discretisation (dt / T_c).
  const double t_s = 0.31;
  for (int k = 0; k < w.count; ++k) w.y_d[k] = k * w.dt >= t_s ? 1.0 : 0.0;
  EXPECT_NEAR(hb::preview_filter(w, T_c), std::exp(-t_s / T_c), w.dt / T_c * std::exp(-t_s / T_c));
}

TEST(PreviewFilter, ConstantHoldAndNoPreview) {
  hb::PreviewWindow w;
  w.count = 50;
  w.dt = 0.004;
  for (int k = 0; k < w.count; ++k) w.y_d[k] = 0.3;
  EXPECT_NEAR(hb::preview_filter(w, 0.2), 0.3, 1e-15);
  // The last sample is held past the end of the window.
  for (int k = 0; k < w.count; ++k) w.y_d[k] = k == w.count - 1 ? 1.0 : 0.0;
  EXPECT_NEAR(hb::preview_filter(w, 0.2), std::exp(-(w.count - 1) * w.dt / 0.2), 1e-15);
  w.count = 1;
  w.y_d[0] = -0.7;
  EXPECT_EQ(hb::preview_filter(w, 0.2), -0.7);
  EXPECT_EQ(hb::preview_filter(w, 0.0), -0.7);
}
