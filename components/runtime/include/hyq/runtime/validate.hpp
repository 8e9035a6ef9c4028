#pragma once
// Input checks shared by every subscriber: a message is applied only when
// every number in it is finite and in range (docs/architecture.md, "Safety").
#include <array>
#include <cmath>
#include <cstddef>

namespace hyq::runtime {

template <std::size_t N>
bool all_finite(const std::array<double, N>& values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

template <std::size_t N>
bool all_within(const std::array<double, N>& values, double lo, double hi) {
  for (double v : values)
    if (!(v >= lo && v <= hi)) return false;
  return true;
}

}  // namespace hyq::runtime
