#pragma once
// Fixed-bin histogram of latencies (1 µs bins up to 20 ms, one overflow bin):
// median and percentiles without allocating in the loop.
#include <array>
#include <cmath>
#include <cstdint>

namespace hyq::runtime {

class LatencyHistogram {
 public:
  static constexpr std::size_t kBins = 20000;  // 1 µs each
  void add(double us) {
    const auto bin = us <= 0 ? 0 : static_cast<std::size_t>(us);
    ++bins_[bin < kBins ? bin : kBins];
    ++count_;
  }
  std::uint64_t count() const { return count_; }
  // The latency at or below which fraction q of the samples lie, in µs (the
  // upper edge of the bin holding the ceil(q N)-th smallest sample).
  double percentile(double q) const {
    if (count_ == 0) return 0;
    const double want = std::ceil(q * static_cast<double>(count_));
    const auto target = static_cast<std::uint64_t>(want < 1 ? 1 : want);
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i <= kBins; ++i) {
      seen += bins_[i];
      if (seen >= target) return static_cast<double>(i) + 1.0;
    }
    return static_cast<double>(kBins);
  }
  void clear() {
    bins_.fill(0);
    count_ = 0;
  }

 private:
  std::array<std::uint64_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
};

}  // namespace hyq::runtime
