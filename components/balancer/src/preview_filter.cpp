// Backwards-in-time low-pass over the reference window (docs/balance_controller.md §3).
#include "hyq/balancer/preview_filter.hpp"

#include <algorithm>
#include <cmath>

namespace hyq::balancer {

double preview_filter(const PreviewWindow& w, double T_c) {
  const int n = std::clamp(w.count, 1, kMaxPreviewSamples);
  if (!(T_c > 0.0) || !(w.dt > 0.0)) return w.y_d[0];
  const double alpha = std::exp(-w.dt / T_c);
  double z = w.y_d[static_cast<size_t>(n - 1)];
  for (int k = n - 2; k >= 0; --k) z = alpha * z + (1.0 - alpha) * w.y_d[static_cast<size_t>(k)];
  return z;
}

}  // namespace hyq::balancer
