#include "hyq/scenario/metrics.hpp"

#include "hyq/balancer/virtual_states.hpp"
#include "hyq/model/types.hpp"
#include "hyq/support_line/motion_mode.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace hyq::scenario {

namespace hl = hyq::support_line;

void StandMetrics::add(const TruthSample& s) {
  // a state sent again (a lockstep backend repeats its first until answered) is one stamp
  if (n_total_ == 0 || s.stamp_ns != last_stamp_) ++n_stamps_;
  ++n_total_;
  last_stamp_ = s.stamp_ns;
  const double h = s.base_position.z();
  if (s.non_foot_contact) ++non_foot_samples_;
  if (s.self_contact) ++self_contact_samples_;
  if (h < fall_height_ || s.non_foot_contact) fell_ = true;
  if (static_cast<double>(s.stamp_ns) < settle_ns_) return;
  ++n_;
  const double d = h - mean_;
  mean_ += d / static_cast<double>(n_);
  m2_ += d * (h - mean_);
  min_ = std::min(min_, h);
  max_ = std::max(max_, h);
}

void StandMetrics::write(Metrics& m) const {
  m["fell"] = fell_;
  m["non_foot_contact_samples"] = static_cast<double>(non_foot_samples_);
  m["self_contact_samples"] = static_cast<double>(self_contact_samples_);
  m["trunk_height_mean_m"] = mean_;
  m["trunk_height_std_m"] = n_ > 1 ? std::sqrt(m2_ / static_cast<double>(n_ - 1)) : 0.0;
  m["trunk_height_min_m"] = n_ ? min_ : 0.0;
  m["trunk_height_max_m"] = n_ ? max_ : 0.0;
  m["ground_truth_samples"] = static_cast<double>(n_total_);
  m["ground_truth_stamps"] = static_cast<double>(n_stamps_);
}

void EstimatorMetrics::add_truth(const TruthSample& s) { truth_.push_back(s); }
void EstimatorMetrics::add_estimate(const EstimateSample& s) { estimates_.push_back(s); }

void EstimatorMetrics::write(Metrics& m) const {
  std::unordered_map<std::uint64_t, std::size_t> by_stamp;
  by_stamp.reserve(truth_.size());
  for (std::size_t i = 0; i < truth_.size(); ++i) by_stamp[truth_[i].stamp_ns] = i;
  double ori2 = 0, vel2 = 0, com_max = 0, ori_max = 0, corrected_max = 0, corrected_last = 0, raw_last = 0;
  std::uint64_t n = 0, unconverged = 0, unpaired = 0, contact_ok = 0, contact_total = 0, offset_valid = 0;
  for (const auto& e : estimates_) {
    if (static_cast<double>(e.stamp_ns) < settle_ns_) continue;
    const auto it = by_stamp.find(e.stamp_ns);
    if (it == by_stamp.end()) {
      ++unpaired;
      continue;
    }
    const TruthSample& t = truth_[it->second];
    if (!e.converged) ++unconverged;
    const double angle =
        Eigen::AngleAxisd(e.orientation.normalized().conjugate() * t.base_orientation.normalized()).angle();
    const double a = std::min(angle, 2 * M_PI - angle);
    ori2 += a * a;
    ori_max = std::max(ori_max, a);
    vel2 += (e.linear_velocity - t.base_linear_velocity).squaredNorm();
    const double com_error = (e.com_position - t.com_position).head<2>().norm();
    com_max = std::max(com_max, com_error);
    if (e.com_offset_valid) {
      // the CoM with the estimated offset of the true one from the model's
      const Eigen::Vector3d corrected = e.com_position + e.orientation.normalized() * e.com_offset_base;
      corrected_last = (corrected - t.com_position).head<2>().norm();
      corrected_max = std::max(corrected_max, corrected_last);
      raw_last = com_error;
      ++offset_valid;
    }
    for (int f = 0; f < 4; ++f) contact_ok += e.contact[f] == t.foot_contact[f];
    contact_total += 4;
    ++n;
  }
  const double dn = n ? static_cast<double>(n) : 1.0;
  m["orientation_rms_deg"] = std::sqrt(ori2 / dn) * 180.0 / M_PI;
  m["orientation_max_deg"] = ori_max * 180.0 / M_PI;
  m["base_velocity_rms_mps"] = std::sqrt(vel2 / dn);
  m["com_xy_error_max_m"] = com_max;
  // with the estimated CoM offset, once valid: the largest and the final error
  m["com_offset_valid_samples"] = static_cast<double>(offset_valid);
  m["com_corrected_xy_error_max_m"] = corrected_max;
  m["com_corrected_xy_error_final_m"] = corrected_last;
  m["com_xy_error_final_m"] = raw_last;
  m["contact_accuracy"] = contact_total ? static_cast<double>(contact_ok) / static_cast<double>(contact_total) : 0.0;
  m["estimator_samples"] = static_cast<double>(n);
  m["estimator_unconverged_samples"] = static_cast<double>(unconverged);
  m["estimator_unpaired_samples"] = static_cast<double>(unpaired);
}

void BalanceMetrics::write(Metrics& m) const {
  // Walk the ground truth in stamp order; the balancer state in force at a
  // truth stamp is the newest one not after it.
  std::vector<BalancerSample> bal = balancer_;
  std::sort(bal.begin(), bal.end(),
            [](const BalancerSample& a, const BalancerSample& b) { return a.stamp_ns < b.stamp_ns; });
  std::vector<const TruthSample*> truth;
  truth.reserve(truth_.size());
  for (const auto& t : truth_) truth.push_back(&t);
  std::sort(truth.begin(), truth.end(),
            [](const TruthSample* a, const TruthSample* b) { return a->stamp_ns < b->stamp_ns; });
  std::size_t j = 0;
  const BalancerSample* current = nullptr;
  std::uint64_t stretch_start = 0, last_stamp = 0;
  bool in_stretch = false, failed = false;
  double balanced_ns = 0, max_distance = 0, max_L = 0, max_L_dot = 0;
  std::uint64_t non_foot = 0, swing_contacts = 0, stretches = 0;
  bool fell = false;
  for (const TruthSample* t : truth) {
    while (j < bal.size() && bal[j].stamp_ns <= t->stamp_ns) current = &bal[j++];
    if (t->non_foot_contact) ++non_foot;
    if (t->base_position.z() < fall_height_) fell = true;
    const bool balancing = current && current->mode == kModeBalance && current->stance_pair != 0;
    if (balancing && !in_stretch) {
      in_stretch = true;
      stretch_start = t->stamp_ns;
      ++stretches;
    }
    if (!balancing) in_stretch = false;
    if (balancing) {
      // stance feet: RF-LH (2) -> legs 1, 2; LF-RH (1) -> legs 0, 3
      const int f1 = current->stance_pair == 2 ? 1 : 0, f2 = current->stance_pair == 2 ? 2 : 3;
      const int s1 = current->stance_pair == 2 ? 0 : 1, s2 = current->stance_pair == 2 ? 3 : 2;
      const bool swing_touch = t->foot_contact[s1] || t->foot_contact[s2];
      if (swing_touch) ++swing_contacts;
      if (swing_touch || t->non_foot_contact || t->base_position.z() < fall_height_) failed = true;
      if (!failed) balanced_ns += static_cast<double>(t->stamp_ns - last_stamp);
      if (static_cast<double>(t->stamp_ns - stretch_start) >= settle_ns_) {
        // horizontal distance of the CoM from the line through the stance feet
        const Eigen::Vector2d a = (t->feet_position[f1] - t->feet_position[f2]).head<2>();
        const Eigen::Vector2d c = (t->com_position - t->feet_position[f2]).head<2>();
        if (a.norm() > 1e-6) max_distance = std::max(max_distance, std::fabs(a.x() * c.y() - a.y() * c.x()) / a.norm());
        max_L = std::max(max_L, std::fabs(current->L));
        max_L_dot = std::max(max_L_dot, std::fabs(current->L_dot));
      }
    }
    last_stamp = t->stamp_ns;
  }
  m["balanced_s"] = balanced_ns * 1e-9;
  m["balance_stretches"] = static_cast<double>(stretches);
  m["max_com_line_distance_m"] = max_distance;
  m["non_foot_contacts"] = static_cast<double>(non_foot);
  m["swing_foot_contacts"] = static_cast<double>(swing_contacts);
  m["settled_max_abs_L"] = max_L;
  m["settled_max_abs_L_dot"] = max_L_dot;
  m["fell"] = fell || (m.count("fell") && std::get<bool>(m.at("fell")));
}

void DisturbanceMetrics::write(Metrics& m) const {
  std::vector<bool> failed(levels_.size(), false);
  std::vector<double> y_h_sum(levels_.size(), 0.0), d_sum(levels_.size(), 0.0);
  std::vector<std::uint64_t> n_steady(levels_.size(), 0);
  auto level_of = [&](std::uint64_t t) -> int {
    for (std::size_t i = 0; i < levels_.size(); ++i)
      if (t >= levels_[i].start_ns && t < levels_[i].end_ns) return static_cast<int>(i);
    return -1;
  };
  for (const auto& b : balancer_) {
    const int i = level_of(b.stamp_ns);
    if (i < 0) continue;
    if (b.mode != BalanceMetrics::kModeBalance) failed[i] = true;  // refused or stopped balancing
    if (static_cast<double>(levels_[i].end_ns - b.stamp_ns) <= steady_ns_) {
      y_h_sum[i] += b.y_h;
      d_sum[i] += b.com_line_distance;
      ++n_steady[i];
    }
  }
  for (const auto& t : truth_) {
    const int i = level_of(t.stamp_ns);
    if (i < 0) continue;
    if (t.non_foot_contact || t.base_position.z() < fall_height_) failed[i] = true;
  }
  // swing-foot contacts: from the stance pair in force at each truth stamp
  {
    std::vector<BalancerSample> bal = balancer_;
    std::sort(bal.begin(), bal.end(),
              [](const BalancerSample& a, const BalancerSample& b) { return a.stamp_ns < b.stamp_ns; });
    std::vector<const TruthSample*> truth;
    for (const auto& t : truth_) truth.push_back(&t);
    std::sort(truth.begin(), truth.end(),
              [](const TruthSample* a, const TruthSample* b) { return a->stamp_ns < b->stamp_ns; });
    std::size_t j = 0;
    const BalancerSample* cur = nullptr;
    for (const TruthSample* t : truth) {
      while (j < bal.size() && bal[j].stamp_ns <= t->stamp_ns) cur = &bal[j++];
      const int i = level_of(t->stamp_ns);
      if (i < 0 || !cur || cur->stance_pair == 0) continue;
      const int s1 = cur->stance_pair == 2 ? 0 : 1, s2 = cur->stance_pair == 2 ? 3 : 2;
      if (t->foot_contact[s1] || t->foot_contact[s2]) failed[i] = true;
    }
  }
  // a level the run did not reach to its end is not survived
  std::uint64_t last_truth = 0;
  for (const auto& t : truth_) last_truth = std::max(last_truth, t.stamp_ns);
  double max_force = 0.0;
  int survived = 0;
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    if (failed[i] || last_truth + 10'000'000 < levels_[i].end_ns) break;
    max_force = levels_[i].force_n;
    ++survived;
  }
  m["max_force_n"] = max_force;
  m["levels_survived"] = static_cast<double>(survived);
  m["levels"] = static_cast<double>(levels_.size());
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    char key[64];
    std::snprintf(key, sizeof key, "steady_y_h_rad_at_%.1fN", levels_[i].force_n);
    m[key] = n_steady[i] ? y_h_sum[i] / static_cast<double>(n_steady[i]) : 0.0;
    std::snprintf(key, sizeof key, "steady_com_line_distance_m_at_%.1fN", levels_[i].force_n);
    m[key] = n_steady[i] ? d_sum[i] / static_cast<double>(n_steady[i]) : 0.0;
  }
}

namespace {

// y_h and y_p of a stance pair from the ground truth (eqs. 1-5 through the
// balancer's own compute_virtual_states, on the true feet and trunk).
bool true_virtual_states(const TruthSample& t, int stance_pair, double& y_h, double& y_p) {
  if (stance_pair != 1 && stance_pair != 2) return false;
  const int front = stance_pair == 1 ? 0 : 1, hind = stance_pair == 1 ? 3 : 2;  // LF-RH, RF-LH
  const Eigen::Matrix3d Rt = t.base_orientation.normalized().toRotationMatrix().transpose();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const auto s = balancer::compute_virtual_states(Rt * (t.feet_position[front] - t.base_position),
                                                  Rt * (t.feet_position[hind] - t.base_position), zero, zero,
                                                  Rt * Eigen::Vector3d::UnitZ(), zero);
  if (!s.valid) return false;
  y_h = s.y_h;
  y_p = s.y_p;
  return true;
}

}  // namespace

void TrackingMetrics::write(Metrics& m) const {
  std::vector<BalancerSample> bal = balancer_;
  std::sort(bal.begin(), bal.end(),
            [](const BalancerSample& a, const BalancerSample& b) { return a.stamp_ns < b.stamp_ns; });
  if (truth_.empty()) {
    write_series(bal, "", m);
    return;
  }
  write_series(bal, "_estimated", m);
  // the same samples with the true y_h and y_p (a sample without a truth at its stamp is left out)
  std::vector<TruthSample> truth = truth_;
  std::sort(truth.begin(), truth.end(),
            [](const TruthSample& a, const TruthSample& b) { return a.stamp_ns < b.stamp_ns; });
  std::vector<BalancerSample> real;
  real.reserve(bal.size());
  double y_h_error = 0;
  std::size_t j = 0;
  for (const BalancerSample& b : bal) {
    while (j < truth.size() && truth[j].stamp_ns < b.stamp_ns) ++j;
    if (j == truth.size() || truth[j].stamp_ns != b.stamp_ns) continue;
    BalancerSample r = b;
    if (b.mode == BalanceMetrics::kModeBalance && !true_virtual_states(truth[j], b.stance_pair, r.y_h, r.y_p)) continue;
    if (b.mode == BalanceMetrics::kModeBalance) y_h_error = std::max(y_h_error, std::fabs(r.y_h - b.y_h));
    real.push_back(r);
  }
  write_series(real, "", m);
  m["y_h_estimate_error_max_rad"] = y_h_error;
  m["tracking_truth_samples"] = static_cast<double>(real.size());
}

void TrackingMetrics::write_series(const std::vector<BalancerSample>& bal, const std::string& suffix,
                                   Metrics& m) const {
  std::vector<ReferenceSample> ref = ref_;
  std::sort(ref.begin(), ref.end(),
            [](const ReferenceSample& a, const ReferenceSample& b) { return a.stamp_ns < b.stamp_ns; });
  // y_d at each balancer stamp: the newest reference not after it
  std::vector<double> y_d(bal.size(), 0.0);
  std::vector<bool> active(bal.size(), false);
  {
    std::size_t j = 0;
    const ReferenceSample* cur = nullptr;
    for (std::size_t i = 0; i < bal.size(); ++i) {
      while (j < ref.size() && ref[j].stamp_ns <= bal[i].stamp_ns) cur = &ref[j++];
      if (cur) y_d[i] = cur->y_d;
      active[i] = cur && cur->balancing && bal[i].mode == BalanceMetrics::kModeBalance;
    }
  }
  double sq = 0;
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < bal.size(); ++i)
    if (active[i]) {
      sq += (bal[i].y_h - y_d[i]) * (bal[i].y_h - y_d[i]);
      ++n;
    }
  // ramps: maximal stretches of consecutive samples where y_d changes
  struct Ramp {
    std::size_t start, end;
    double from, to;
  };
  std::vector<Ramp> ramps;
  constexpr double kEps = 1e-9;
  for (std::size_t i = 1; i < bal.size(); ++i) {
    if (!active[i] || !active[i - 1] || std::fabs(y_d[i] - y_d[i - 1]) <= kEps) continue;
    std::size_t e = i;
    while (e + 1 < bal.size() && active[e + 1] && std::fabs(y_d[e + 1] - y_d[e]) > kEps &&
           (y_d[e + 1] - y_d[e]) * (y_d[i] - y_d[i - 1]) > 0)
      ++e;
    ramps.push_back({i - 1, e, y_d[i - 1], y_d[e]});
    i = e;
  }
  double over_fast = 0, over_slow = 0;
  int n_fast = 0, n_slow = 0;
  bool lean_ok = !ramps.empty();
  int leans = 0;
  for (std::size_t r = 0; r < ramps.size(); ++r) {
    const Ramp& rp = ramps[r];
    const double D = rp.to - rp.from;
    if (std::fabs(D) < 1e-4) continue;
    // linear ramps only (a sine's half-waves also change monotonically)
    const double slope0 = y_d[rp.start + 1] - y_d[rp.start];
    bool linear = true;
    for (std::size_t i = rp.start + 1; i <= rp.end; ++i)
      linear = linear && std::fabs((y_d[i] - y_d[i - 1]) - slope0) <= 0.05 * std::fabs(slope0) + 1e-12;
    if (!linear) continue;
    // the hold after the ramp: until the next ramp starts or balancing ends
    std::size_t hold_end = rp.end;
    const std::size_t next = r + 1 < ramps.size() ? ramps[r + 1].start : bal.size();
    while (hold_end + 1 < next && active[hold_end + 1]) ++hold_end;
    double excursion = 0;
    for (std::size_t i = rp.end; i <= hold_end; ++i)
      excursion = std::max(excursion, (bal[i].y_h - rp.to) * (D > 0 ? 1 : -1));
    const double pct = 100.0 * excursion / std::fabs(D);
    const bool fast = static_cast<double>(bal[rp.end].stamp_ns - bal[rp.start].stamp_ns) <= fast_max_ns_;
    if (fast)
      over_fast = std::max(over_fast, pct), ++n_fast;
    else
      over_slow = std::max(over_slow, pct), ++n_slow;
    // leaning in anticipation: y_p over the window before the ramp moves the
    // way it has moved by the end of the hold
    std::size_t before = rp.start;
    while (before > 0 && active[before - 1] &&
           static_cast<double>(bal[rp.start].stamp_ns - bal[before - 1].stamp_ns) <= lean_ns_)
      --before;
    const double early = bal[rp.start].y_p - bal[before].y_p;
    // by the middle of the hold (its end already leans towards the next ramp)
    const double total = bal[(rp.end + hold_end) / 2].y_p - bal[before].y_p;
    const bool leans_ahead = early * total > 0 && std::fabs(early) > 1e-4;
    leans += leans_ahead;
    lean_ok = lean_ok && leans_ahead;
  }
  m["tracking_rms_rad" + suffix] = n ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
  m["overshoot_fast_pct" + suffix] = over_fast;
  m["overshoot_slow_pct" + suffix] = over_slow;
  m["ramps_fast" + suffix] = static_cast<double>(n_fast);
  m["ramps_slow" + suffix] = static_cast<double>(n_slow);
  m["ramps_leaning_ahead" + suffix] = static_cast<double>(leans);
  m["lean_before_ramp" + suffix] = lean_ok;
}

std::string to_string(const Value& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const double* d = std::get_if<double>(&v)) {
    char buf[64];
    if (std::isfinite(*d) && *d == std::floor(*d) && std::fabs(*d) < 1e15)
      std::snprintf(buf, sizeof buf, "%.0f", *d);
    else if (std::isfinite(*d))
      std::snprintf(buf, sizeof buf, "%.9g", *d);
    else
      std::snprintf(buf, sizeof buf, "null");
    return buf;
  }
  const std::string& s = std::get<std::string>(v);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {  // control characters (RFC 8259)
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += esc;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string to_json(const Metrics& m) {
  std::ostringstream os;
  os << "{\n";
  std::size_t i = 0;
  for (const auto& [k, v] : m) {
    os << "  \"" << k << "\": " << to_string(v) << (++i < m.size() ? ",\n" : "\n");
  }
  os << "}\n";
  return os.str();
}

Verdict evaluate(const Metrics& m, const std::vector<Criterion>& criteria) {
  Verdict verdict;
  for (const Criterion& c : criteria) {
    const auto it = m.find(c.metric);
    if (it == m.end()) {
      verdict.pass = false;
      verdict.failures.push_back(c.metric + ": no such metric");
      continue;
    }
    bool ok = false;
    if (c.op == "equals") {
      ok = it->second == c.value;
    } else if (const double* x = std::get_if<double>(&it->second)) {
      const double* lim = std::get_if<double>(&c.value);
      ok = lim && (c.op == "max" ? *x <= *lim : c.op == "min" ? *x >= *lim : false);
    }
    if (!ok) {
      verdict.pass = false;
      verdict.failures.push_back(c.metric + " = " + to_string(it->second) + ", required " + c.op + " " +
                                 to_string(c.value));
    }
  }
  return verdict;
}

const char* WalkMetrics::mode_name(int mode) {
  hl::MotionMode m;
  return hl::motion_mode_from_value(mode, m) ? hl::short_name(m) : "unknown";
}

void WalkMetrics::write(Metrics& m) const {
  auto by_stamp = [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; };
  std::vector<ModeSample> modes = modes_;
  std::sort(modes.begin(), modes.end(), by_stamp);
  std::vector<BalancerSample> bal = balancer_;
  std::sort(bal.begin(), bal.end(), by_stamp);
  std::vector<TruthSample> truth = truth_;
  std::sort(truth.begin(), truth.end(), by_stamp);

  const Span span = write_timing(modes, m);
  write_mode_peaks(modes, bal, m);
  write_swing_touches(modes, truth, m);
  if (has_limits_ && !joints_.empty() && span.walking) write_joint_margins(bal, span, m);
  write_bridge_contacts(truth, m);
}

// The walk's time, from the first lift-off (the mode leaves FullStance) to
// the final FullStance, and its steps.
WalkMetrics::Span WalkMetrics::write_timing(const std::vector<ModeSample>& modes, Metrics& m) const {
  Span span;
  std::uint64_t steps = 0;
  int previous = -1;
  for (const ModeSample& s : modes) {
    const bool full_stance = s.mode == static_cast<int>(hl::MotionMode::FullStance);
    if (!span.walking && !full_stance) {
      span.walking = true;
      span.start_ns = s.stamp_ns;
    } else if (span.walking && !span.finished && full_stance) {
      span.finished = true;
      span.end_ns = s.stamp_ns;
    }
    // a step: a touch-down (TD14, TD23) that ends
    hl::MotionMode previous_mode;
    if (hl::motion_mode_from_value(previous, previous_mode) && hl::is_touch_down(previous_mode) && s.mode != previous)
      ++steps;
    previous = s.mode;
  }
  m["time_s"] = span.finished ? static_cast<double>(span.end_ns - span.start_ns) * 1e-9 : -1.0;
  m["walk_finished"] = span.finished;
  m["steps"] = static_cast<double>(steps);
  m["cycles"] = static_cast<double>(steps) / 2.0;
  return span;
}

void WalkMetrics::write_mode_peaks(const std::vector<ModeSample>& modes, const std::vector<BalancerSample>& bal,
                                   Metrics& m) const {
  // the largest |L_dot| per motion mode
  std::map<std::string, double> peak;
  std::size_t k = 0;
  int mode = -1;
  for (const BalancerSample& b : bal) {
    while (k < modes.size() && modes[k].stamp_ns <= b.stamp_ns) mode = modes[k++].mode;
    if (mode < 0 || b.stance_pair == 0) continue;
    double& p = peak[mode_name(mode)];
    p = std::max(p, std::abs(b.L_dot));
  }
  for (const auto& [name, v] : peak) m["max_abs_L_dot_" + name] = v;
}

void WalkMetrics::write_swing_touches(const std::vector<ModeSample>& modes, const std::vector<TruthSample>& truth,
                                      Metrics& m) const {
  // swing feet on the ground, per motion mode of the walk's sequence
  // (samples): LF and RH swing in the 14 modes, RF and LH in the 23 modes.
  // While moving along the line and towards the line intersection a swing
  // foot must never touch.
  std::map<std::string, double> swing_touch;
  double swing_touch_moving = 0;
  std::size_t k = 0;
  int mode = -1;
  for (const TruthSample& t : truth) {
    while (k < modes.size() && modes[k].stamp_ns <= t.stamp_ns) mode = modes[k++].mode;
    hl::MotionMode mm;
    if (!hl::motion_mode_from_value(mode, mm) || !hl::in_walk_sequence(mm)) continue;
    const hl::StanceLegs legs = hl::stance_legs(hl::stance_pair(mm));
    double& n = swing_touch[hl::short_name(mm)];
    if (t.foot_contact[model::leg_index(legs.swing[0])] || t.foot_contact[model::leg_index(legs.swing[1])]) {
      n += 1;
      if (hl::is_moving(mm)) swing_touch_moving += 1;
    }
  }
  for (int md = static_cast<int>(hl::MotionMode::LiftOff14); md <= static_cast<int>(hl::MotionMode::TouchDown23); ++md)
    m[std::string("swing_foot_contacts_") + mode_name(md)] = swing_touch[mode_name(md)];
  m["swing_foot_contacts_moving"] = swing_touch_moving;
}

void WalkMetrics::write_joint_margins(const std::vector<BalancerSample>& bal, const Span& span, Metrics& m) const {
  auto by_stamp = [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; };
  // the stance legs' distance from their joint limits while walking (from
  // the first lift-off to the final FullStance, or to the end), under the
  // stance pair the balancer reports at each joint state's stamp
  {
    std::vector<JointSample> js = joints_;
    std::sort(js.begin(), js.end(), by_stamp);
    const std::uint64_t t_stop = span.finished ? span.end_ns : std::numeric_limits<std::uint64_t>::max();
    double least = std::numeric_limits<double>::infinity();
    int least_joint = -1;
    std::uint64_t least_at = 0;
    std::size_t kb = 0;
    int pair = 0;
    for (const JointSample& j : js) {
      if (j.stamp_ns < span.start_ns || j.stamp_ns > t_stop) continue;
      while (kb < bal.size() && bal[kb].stamp_ns <= j.stamp_ns) pair = bal[kb++].stance_pair;
      if (pair != 1 && pair != 2) continue;
      const int legs[2] = {pair == 1 ? 0 : 1, pair == 1 ? 3 : 2};  // LF-RH or RF-LH
      for (const int leg : legs)
        for (int k = 0; k < 3; ++k) {
          const int i = 3 * leg + k;
          const double margin = std::min(j.q[i] - limits_.lower[i], limits_.upper[i] - j.q[i]);
          if (margin < least) {
            least = margin;
            least_joint = i;
            least_at = j.stamp_ns;
          }
        }
    }
    if (least_joint >= 0) {
      m["stance_joint_limit_margin_min_rad"] = least;
      m["stance_joint_limit_margin_joint"] = model::short_joint_name(least_joint);
      m["stance_joint_limit_margin_at_s"] = static_cast<double>(least_at) * 1e-9;
    }
  }
}

void WalkMetrics::write_bridge_contacts(const std::vector<TruthSample>& truth, Metrics& m) const {
  // contacts: off the bridge's top while over the pit; non-foot; the end
  const double x0 = bridge_.start_x, x1 = bridge_.start_x + bridge_.length, half = bridge_.width / 2;
  const double top_z = bridge_.height + bridge_.foot_radius;
  std::uint64_t off = 0, non_foot = 0, self = 0;
  double margin = 1e9;
  std::array<bool, 4> was_off{};
  bool fell = false;
  for (const TruthSample& t : truth) {
    if (t.non_foot_contact) ++non_foot;
    if (t.self_contact) ++self;
    if (t.base_position.z() < fall_height_) fell = true;
    for (int f = 0; f < 4; ++f) {
      bool is_off = false;
      if (t.foot_contact[f]) {
        const Eigen::Vector3d& p = t.feet_position[f];
        const bool over_pit = p.x() > x0 && p.x() < x1;
        const bool on_top_level = std::abs(p.z() - top_z) < 0.01;
        if (over_pit) {
          is_off = !on_top_level || std::abs(p.y()) > half;
          margin = std::min(margin, half - std::abs(p.y()));
        } else {
          is_off = !on_top_level;  // the pit's floor or a wall
        }
      }
      if (is_off && !was_off[f]) ++off;
      was_off[f] = is_off;
    }
  }
  bool crossed = !truth.empty();
  if (crossed)
    for (int f = 0; f < 4; ++f)
      crossed = crossed && truth.back().foot_contact[f] && truth.back().feet_position[f].x() > x1;
  m["crossed"] = crossed;
  m["foot_off_bridge"] = static_cast<double>(off);
  m["foot_edge_margin_min_m"] = margin < 1e9 ? margin : 0.0;
  m["non_foot_contacts"] = static_cast<double>(non_foot);
  m["self_contacts"] = static_cast<double>(self);  // samples with two legs (or a leg and the trunk) touching
  m["walk_fell"] = fell;
}

}  // namespace hyq::scenario
