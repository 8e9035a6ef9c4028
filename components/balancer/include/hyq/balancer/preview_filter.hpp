#pragma once
// Preview filter (docs/balance_controller.md §3): a first-order low-pass of time constant T_c run
// backwards in time over the reference window, cancelling the zero (1 - T_c s):
//   y_c(t) = (1/T_c) int_t^inf exp(-(tau - t)/T_c) y_d(tau) d tau
// Discretely: z_{N-1} = y_d(t_{N-1}) (the last sample is held past the end),
// z_k = alpha z_{k+1} + (1 - alpha) y_d(t_k), alpha = exp(-dt/T_c); y_c = z_0.
// Exact for a y_d that is constant over each sample interval [t_k, t_k + dt).
#include "hyq/balancer/types.hpp"

namespace hyq::balancer {

/// y_c = z_0. Requires 1 <= count <= kMaxPreviewSamples, dt > 0, T_c > 0
/// (T_c <= 0 returns y_d[0]).
double preview_filter(const PreviewWindow& w, double T_c);

}  // namespace hyq::balancer
