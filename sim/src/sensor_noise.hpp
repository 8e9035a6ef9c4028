#pragma once
// Seeded Gaussian sensor noise and constant biases of the simulated
// encoders and IMU (off by default). One generator, drawn in a fixed order,
// so a seed gives the same noise sequence every run.
#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace hyq::sim {

struct NoiseParams {
  bool enabled = false;
  double encoder_q_std = 0, encoder_qd_std = 0;
  double gyro_std = 0, accel_std = 0, orientation_std = 0;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), accel_bias = Eigen::Vector3d::Zero();
};

class SensorNoise {
 public:
  SensorNoise(const NoiseParams& p, std::uint64_t seed) : p_(p), rng_(seed) {}
  double gauss(double std) { return std > 0 ? std * normal_(rng_) : 0.0; }
  Eigen::Vector3d gauss3(double std) { return Eigen::Vector3d(gauss(std), gauss(std), gauss(std)); }
  const NoiseParams& params() const { return p_; }
  bool enabled() const { return p_.enabled; }

 private:
  NoiseParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace hyq::sim
