// hyq::scenario metrics: StandMetrics statistics and falls, evaluate() and
// the JSON writer (checked with a small strict JSON parser).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "hyq/scenario/metrics.hpp"

namespace sc = hyq::scenario;

namespace {

constexpr std::uint64_t kS = 1'000'000'000;

sc::TruthSample sample(double t_s, double z, bool non_foot = false) {
  sc::TruthSample s;
  s.stamp_ns = static_cast<std::uint64_t>(std::llround(t_s * 1e9));
  s.base_position = Eigen::Vector3d(0.1, -0.2, z);
  s.non_foot_contact = non_foot;
  return s;
}

double num(const sc::Metrics& m, const std::string& k) { return std::get<double>(m.at(k)); }

// A strict parser of one flat JSON object (RFC 8259 grammar for its values:
// strings, numbers, true/false/null). Values are kept as their raw text.
class FlatJson {
 public:
  explicit FlatJson(const std::string& text) : s_(text) {}
  std::optional<std::map<std::string, std::string>> parse() {
    std::map<std::string, std::string> out;
    ws();
    if (!eat('{')) return std::nullopt;
    ws();
    if (eat('}')) return end() ? std::optional(out) : std::nullopt;
    do {
      ws();
      std::string key;
      if (!string(key)) return std::nullopt;
      ws();
      if (!eat(':')) return std::nullopt;
      ws();
      const std::size_t start = i_;
      if (!value()) return std::nullopt;
      out[key] = s_.substr(start, i_ - start);
      ws();
    } while (eat(','));
    if (!eat('}')) return std::nullopt;
    return end() ? std::optional(out) : std::nullopt;
  }
  // The decoded content of a JSON string literal.
  static std::optional<std::string> decode(const std::string& literal) {
    FlatJson p(literal);
    std::string out;
    if (!p.string(out) || p.i_ != literal.size()) return std::nullopt;
    return out;
  }

 private:
  bool end() {
    ws();
    return i_ == s_.size();
  }
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  bool eat(char c) {
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  bool lit(const char* w) {
    const std::string word(w);
    if (s_.compare(i_, word.size(), word) != 0) return false;
    i_ += word.size();
    return true;
  }
  bool string(std::string& out) {
    if (!eat('"')) return false;
    while (i_ < s_.size()) {
      const char c = s_[i_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return false;  // raw control characters are not allowed
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) return false;
      const char e = s_[i_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          if (i_ + 4 > s_.size()) return false;
          for (int k = 0; k < 4; ++k)
            if (!std::isxdigit(static_cast<unsigned char>(s_[i_ + k]))) return false;
          out += static_cast<char>(std::strtol(s_.substr(i_, 4).c_str(), nullptr, 16));  // ASCII is enough here
          i_ += 4;
          break;
        }
        default:
          return false;
      }
    }
    return false;
  }
  bool digits() {
    const std::size_t start = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    return i_ > start;
  }
  bool number() {
    eat('-');
    if (eat('0')) {
    } else if (!digits()) {
      return false;
    }
    if (eat('.') && !digits()) return false;
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (!eat('+')) eat('-');
      if (!digits()) return false;
    }
    return true;
  }
  bool value() {
    if (i_ >= s_.size()) return false;
    std::string ignored;
    if (s_[i_] == '"') return string(ignored);
    if (lit("true") || lit("false") || lit("null")) return true;
    return number();
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

}  // namespace

// ---- the parser itself (so that its verdicts mean something) -------------------

TEST(FlatJsonParser, AcceptsValidAndRejectsInvalid) {
  EXPECT_TRUE(FlatJson("{\"a\": 1, \"b\": -0.5e-3, \"c\": \"x\\\"y\", \"d\": true, \"e\": null}").parse());
  EXPECT_TRUE(FlatJson("{}").parse());
  EXPECT_FALSE(FlatJson("{\"a\": 1,}").parse());
  EXPECT_FALSE(FlatJson("{\"a\": 01}").parse());
  EXPECT_FALSE(FlatJson("{\"a\": nan}").parse());
  EXPECT_FALSE(FlatJson("{\"a\": \"tab\there\"}").parse());
  EXPECT_FALSE(FlatJson("{\"a\": 1} x").parse());
  EXPECT_FALSE(FlatJson("{\"a\" 1}").parse());
}

// ---- StandMetrics ---------------------------------------------------------------

TEST(StandMetrics, MeanAndStdOnlyAfterSettling) {
  sc::StandMetrics s(1.0, 0.3);
  s.add(sample(0.0, 0.90));  // before settling: ignored by the statistics
  s.add(sample(0.5, 0.40));
  s.add(sample(1.0, 0.50));
  s.add(sample(1.5, 0.52));
  s.add(sample(2.0, 0.54));
  sc::Metrics m;
  s.write(m);
  // heights 0.50, 0.52, 0.54: mean 0.52, sample std sqrt((0.02^2 + 0 + 0.02^2) / 2) = 0.02
  EXPECT_NEAR(num(m, "trunk_height_mean_m"), 0.52, 1e-12);
  EXPECT_NEAR(num(m, "trunk_height_std_m"), 0.02, 1e-12);
  EXPECT_NEAR(num(m, "trunk_height_min_m"), 0.50, 1e-12);
  EXPECT_NEAR(num(m, "trunk_height_max_m"), 0.54, 1e-12);
  EXPECT_EQ(num(m, "ground_truth_samples"), 5.0);
  EXPECT_EQ(s.samples(), 5u);
  EXPECT_EQ(s.last_stamp_ns(), 2 * kS);
  EXPECT_EQ(std::get<bool>(m.at("fell")), false);
  EXPECT_EQ(num(m, "non_foot_contact_samples"), 0.0);
}

TEST(StandMetrics, OneSampleAfterSettlingHasZeroStd) {
  sc::StandMetrics s(0.5, 0.3);
  s.add(sample(0.7, 0.55));
  sc::Metrics m;
  s.write(m);
  EXPECT_DOUBLE_EQ(num(m, "trunk_height_mean_m"), 0.55);
  EXPECT_EQ(num(m, "trunk_height_std_m"), 0.0);
}

TEST(StandMetrics, NoSampleAfterSettlingGivesZeros) {
  sc::StandMetrics s(5.0, 0.3);
  s.add(sample(1.0, 0.55));
  sc::Metrics m;
  s.write(m);
  EXPECT_EQ(num(m, "trunk_height_mean_m"), 0.0);
  EXPECT_EQ(num(m, "trunk_height_min_m"), 0.0);
  EXPECT_EQ(num(m, "trunk_height_max_m"), 0.0);
  EXPECT_EQ(num(m, "ground_truth_samples"), 1.0);
}

TEST(StandMetrics, LowTrunkIsAFallEvenWhileSettling) {
  sc::StandMetrics s(1.0, 0.3);
  s.add(sample(0.2, 0.29));
  s.add(sample(1.5, 0.55));
  EXPECT_TRUE(s.fell());
  sc::Metrics m;
  s.write(m);
  EXPECT_EQ(std::get<bool>(m.at("fell")), true);
}

TEST(StandMetrics, AtTheFallHeightIsNoFall) {
  sc::StandMetrics s(0.0, 0.3);
  s.add(sample(0.1, 0.3));
  EXPECT_FALSE(s.fell());
}

TEST(StandMetrics, NonFootContactIsAFallAndCounted) {
  sc::StandMetrics s(1.0, 0.3);
  s.add(sample(1.1, 0.55, true));
  s.add(sample(1.2, 0.55, true));
  s.add(sample(1.3, 0.55, false));
  EXPECT_TRUE(s.fell());
  sc::Metrics m;
  s.write(m);
  EXPECT_EQ(num(m, "non_foot_contact_samples"), 2.0);
}

TEST(StandMetrics, SelfContactIsCountedButIsNoFall) {
  sc::StandMetrics s(1.0, 0.3);
  sc::TruthSample a = sample(1.1, 0.55);
  a.self_contact = true;
  s.add(a);
  s.add(sample(1.2, 0.55));
  EXPECT_FALSE(s.fell());
  sc::Metrics m;
  s.write(m);
  EXPECT_EQ(num(m, "self_contact_samples"), 1.0);
  EXPECT_EQ(num(m, "non_foot_contact_samples"), 0.0);
}

// ---- evaluate ---------------------------------------------------------------------

TEST(Evaluate, PassingCriteria) {
  const sc::Metrics m{{"fell", false}, {"err", 0.01}, {"rtf", 2.0}, {"mode", std::string("lockstep")}};
  const sc::Verdict v = sc::evaluate(m, {{"fell", "equals", false},
                                         {"err", "max", 0.01},  // bounds are inclusive
                                         {"rtf", "min", 2.0},
                                         {"mode", "equals", std::string("lockstep")}});
  EXPECT_TRUE(v.pass);
  EXPECT_TRUE(v.failures.empty());
}

TEST(Evaluate, EachFailureIsOneLineNamingTheMetric) {
  const sc::Metrics m{{"fell", true}, {"err", 0.05}, {"rtf", 0.5}};
  const sc::Verdict v = sc::evaluate(m, {{"fell", "equals", false}, {"err", "max", 0.01}, {"rtf", "min", 1.0}});
  EXPECT_FALSE(v.pass);
  ASSERT_EQ(v.failures.size(), 3u);
  EXPECT_EQ(v.failures[0].rfind("fell", 0), 0u) << v.failures[0];
  EXPECT_EQ(v.failures[1].rfind("err", 0), 0u) << v.failures[1];
  EXPECT_EQ(v.failures[2].rfind("rtf", 0), 0u) << v.failures[2];
  for (const auto& f : v.failures) EXPECT_EQ(f.find('\n'), std::string::npos);
}

TEST(Evaluate, MissingMetricFails) {
  const sc::Verdict v = sc::evaluate({{"a", 1.0}}, {{"nope", "max", 1.0}});
  EXPECT_FALSE(v.pass);
  ASSERT_EQ(v.failures.size(), 1u);
  EXPECT_NE(v.failures[0].find("nope"), std::string::npos);
  EXPECT_NE(v.failures[0].find("no such metric"), std::string::npos);
}

TEST(Evaluate, EqualsComparesTypeAndValue) {
  const sc::Metrics m{{"n", 3.0}, {"b", true}};
  EXPECT_TRUE(sc::evaluate(m, {{"n", "equals", 3.0}}).pass);
  EXPECT_FALSE(sc::evaluate(m, {{"n", "equals", 3.5}}).pass);
  EXPECT_FALSE(sc::evaluate(m, {{"b", "equals", 1.0}}).pass);  // a bool is not the number 1
}

TEST(Evaluate, BoundOnANonNumberOrUnknownOpFails) {
  const sc::Metrics m{{"b", true}, {"x", 1.0}};
  EXPECT_FALSE(sc::evaluate(m, {{"b", "max", 2.0}}).pass);
  EXPECT_FALSE(sc::evaluate(m, {{"x", "max", true}}).pass);
  EXPECT_FALSE(sc::evaluate(m, {{"x", "below", 2.0}}).pass);
}

TEST(Evaluate, NoCriteriaPasses) { EXPECT_TRUE(sc::evaluate({{"x", 1.0}}, {}).pass); }

// ---- to_json / to_string --------------------------------------------------------

TEST(ToJson, ParsesAndHoldsEveryMetric) {
  sc::StandMetrics s(0.0, 0.3);
  s.add(sample(0.1, 0.55));
  s.add(sample(0.2, 0.56));
  sc::Metrics m;
  s.write(m);
  m["scenario"] = std::string("stand \"quoted\" \\ back\nslash");
  m["passed"] = true;
  const std::string json = sc::to_json(m);
  const auto parsed = FlatJson(json).parse();
  ASSERT_TRUE(parsed) << json;
  EXPECT_EQ(parsed->size(), m.size());
  for (const auto& [k, v] : m) EXPECT_EQ(parsed->count(k), 1u) << k;
  EXPECT_EQ(parsed->at("fell"), "false");
  EXPECT_EQ(parsed->at("passed"), "true");
  EXPECT_EQ(parsed->at("ground_truth_samples"), "2");
  EXPECT_EQ(FlatJson::decode(parsed->at("scenario")), std::get<std::string>(m["scenario"]));
  EXPECT_NEAR(std::strtod(parsed->at("trunk_height_mean_m").c_str(), nullptr), 0.555, 1e-9);
}

TEST(ToJson, IntegersPrintWithoutDecimals) {
  EXPECT_EQ(sc::to_string(42.0), "42");
  EXPECT_EQ(sc::to_string(0.0), "0");
  EXPECT_EQ(sc::to_string(-7.0), "-7");
  EXPECT_EQ(sc::to_string(123456789012.0), "123456789012");
  const auto parsed = FlatJson(sc::to_json({{"steps", 3000.0}})).parse();
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->at("steps"), "3000");
}

TEST(ToJson, FractionsKeepNineSignificantDigits) {
  EXPECT_EQ(sc::to_string(0.5), "0.5");
  EXPECT_NEAR(std::strtod(sc::to_string(0.123456789).c_str(), nullptr), 0.123456789, 1e-15);
  EXPECT_NEAR(std::strtod(sc::to_string(1e-7).c_str(), nullptr), 1e-7, 1e-20);
}

TEST(ToJson, NonFiniteNumbersBecomeNull) {
  const sc::Metrics m{{"a", std::numeric_limits<double>::quiet_NaN()},
                      {"b", std::numeric_limits<double>::infinity()},
                      {"c", 1e300 * 1e300 * -1}};
  const auto parsed = FlatJson(sc::to_json(m)).parse();
  ASSERT_TRUE(parsed) << sc::to_json(m);
  EXPECT_EQ(parsed->at("a"), "null");
  EXPECT_EQ(parsed->at("b"), "null");
  EXPECT_EQ(parsed->at("c"), "null");
}

TEST(ToJson, HugeIntegersStayValidNumbers) {
  const auto parsed = FlatJson(sc::to_json({{"big", 1e20}, {"neg", -1e16}})).parse();
  ASSERT_TRUE(parsed);
  EXPECT_DOUBLE_EQ(std::strtod(parsed->at("big").c_str(), nullptr), 1e20);
}

TEST(ToJson, EmptyMetricsIsAnEmptyObject) {
  const auto parsed = FlatJson(sc::to_json({})).parse();
  ASSERT_TRUE(parsed);
  EXPECT_TRUE(parsed->empty());
}

// BUG (reported, minor): to_string escapes '"', '\\' and '\n' only; any other
// control character (tab, carriage return, ...) is written raw, which JSON
// forbids inside a string, so metrics.json does not parse (e.g. a scenario
// name with a tab).
TEST(ToJson, ControlCharactersInStringsAreEscaped) {
  const sc::Metrics m{{"scenario", std::string("a\tb\rc")}};
  const auto parsed = FlatJson(sc::to_json(m)).parse();
  ASSERT_TRUE(parsed) << sc::to_json(m);
  EXPECT_EQ(FlatJson::decode(parsed->at("scenario")), std::string("a\tb\rc"));
}

// EstimatorMetrics pairs estimate and truth by stamp and measures the errors
// it was given.
TEST(EstimatorMetrics, MeasuresKnownErrorsOfPairedSamples) {
  sc::EstimatorMetrics em(1.0);
  for (int k = 0; k < 3000; ++k) {
    const std::uint64_t stamp = static_cast<std::uint64_t>(k) * 1000000;
    sc::TruthSample t;
    t.stamp_ns = stamp;
    t.base_orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    t.base_linear_velocity = Eigen::Vector3d(0.1, 0, 0);
    t.com_position = Eigen::Vector3d(0.01, 0.0, 0.55);
    t.foot_contact = {true, true, true, true};
    em.add_truth(t);
    if (k % 10 == 5) continue;  // some estimates missing: they are not samples
    sc::EstimateSample e;
    e.stamp_ns = stamp;
    e.converged = true;
    // 1 degree about x, 3 cm/s along y, CoM 4 mm off in y (5 mm in the last one)
    e.orientation = t.base_orientation * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 180, Eigen::Vector3d::UnitX()));
    e.linear_velocity = t.base_linear_velocity + Eigen::Vector3d(0, 0.03, 0);
    e.com_position = t.com_position + Eigen::Vector3d(0, k == 2999 ? 0.005 : 0.004, 0.2);
    e.contact = {true, true, true, k % 4 != 0};  // rh wrong on a quarter of the samples
    em.add_estimate(e);
  }
  sc::Metrics m;
  em.write(m);
  EXPECT_NEAR(std::get<double>(m["orientation_rms_deg"]), 1.0, 1e-9);
  EXPECT_NEAR(std::get<double>(m["base_velocity_rms_mps"]), 0.03, 1e-12);
  EXPECT_NEAR(std::get<double>(m["com_xy_error_max_m"]), 0.005, 1e-12);
  // after settling: 2000 stamps, 200 without an estimate (all odd), 500 of the rest with rh wrong
  EXPECT_NEAR(std::get<double>(m["contact_accuracy"]), 1.0 - (500.0 / 1800.0) / 4, 1e-12);
  EXPECT_EQ(std::get<double>(m["estimator_samples"]), 1800.0);  // 2000 after settling, 1 in 10 missing
}

// TrackingMetrics on a synthetic response: a first-order lag with a known
// overshoot after each ramp, y_p leaning ahead of the ramps.
TEST(TrackingMetrics, FindsRampsAndMeasuresOvershootAndLean) {
  sc::TrackingMetrics tm(1.0, 0.5);
  const double dt = 0.004;
  auto y_d_at = [](double t) {
    if (t < 2.0) return 0.0;
    if (t < 2.5) return 0.1 * (t - 2.0) / 0.5;  // fast ramp up
    if (t < 6.0) return 0.1;
    if (t < 9.0) return 0.1 - 0.1 * (t - 6.0) / 3.0;  // slow ramp down
    if (t < 12.0) return 0.0;
    return 0.02 * std::sin(t - 12.0);  // a sine: not a ramp
  };
  for (int k = 0; k < 4000; ++k) {
    const double t = k * dt;
    sc::ReferenceSample r;
    r.stamp_ns = static_cast<std::uint64_t>(std::llround(t * 1e9));
    r.y_d = y_d_at(t);
    r.balancing = true;
    tm.add_reference(r);
    sc::BalancerSample b;
    b.stamp_ns = r.stamp_ns;
    b.mode = sc::BalanceMetrics::kModeBalance;
    b.stance_pair = 2;
    // y_h: the reference, plus a bump of 6 % of the fast ramp after it and 2 % after the slow one
    b.y_h = y_d_at(t);
    if (t > 2.6 && t < 3.0) b.y_h += 0.006;
    if (t > 9.2 && t < 9.6) b.y_h -= 0.002;
    // y_p: moves toward its final value 0.3 s before each ramp
    b.y_p = -0.5 * y_d_at(t + 0.3);
    tm.add_balancer(b);
  }
  sc::Metrics m;
  tm.write(m);
  EXPECT_EQ(std::get<double>(m["ramps_fast"]), 1.0);
  EXPECT_EQ(std::get<double>(m["ramps_slow"]), 1.0);
  EXPECT_NEAR(std::get<double>(m["overshoot_fast_pct"]), 6.0, 1e-6);
  EXPECT_NEAR(std::get<double>(m["overshoot_slow_pct"]), 2.0, 1e-6);
  EXPECT_TRUE(std::get<bool>(m["lean_before_ramp"]));
  EXPECT_GT(std::get<double>(m["tracking_rms_rad"]), 0.0);
  EXPECT_LT(std::get<double>(m["tracking_rms_rad"]), 0.003);
}

// With the ground truth the figures are the true ones: here the balancer
// believes it tracks y_d exactly, while the true y_h (from the feet and the
// trunk, eqs. 1-5) overshoots the fast ramp by 6 %.
TEST(TrackingMetrics, WithTheTruthTheOvershootIsTheTrueOne) {
  sc::TrackingMetrics tm(1.0, 0.5);
  const double dt = 0.004;
  auto y_d_at = [](double t) { return t < 2.0 ? 0.0 : t < 2.5 ? 0.1 * (t - 2.0) / 0.5 : 0.1; };
  for (int k = 0; k < 1500; ++k) {
    const double t = k * dt;
    const auto stamp = static_cast<std::uint64_t>(std::llround(t * 1e9));
    tm.add_reference({stamp, y_d_at(t), true});
    sc::BalancerSample b;
    b.stamp_ns = stamp;
    b.mode = sc::BalanceMetrics::kModeBalance;
    b.stance_pair = 2;  // RF-LH
    b.y_h = y_d_at(t);
    tm.add_balancer(b);
    // the trunk level at the origin, the feet 0.6 m below it along x: the
    // pivot's angle about the line is the true y_h (eq. 4)
    const double y_h = y_d_at(t) + (t > 2.6 && t < 3.0 ? 0.006 : 0.0), r = 0.6;
    sc::TruthSample g;
    g.stamp_ns = stamp;
    g.feet_position[1] = Eigen::Vector3d(0.4, -r * std::sin(y_h), -r * std::cos(y_h));
    g.feet_position[2] = Eigen::Vector3d(-0.4, -r * std::sin(y_h), -r * std::cos(y_h));
    tm.add_truth(g);
  }
  sc::Metrics m;
  tm.write(m);
  EXPECT_EQ(std::get<double>(m["ramps_fast"]), 1.0);
  EXPECT_NEAR(std::get<double>(m["overshoot_fast_pct"]), 6.0, 1e-6);
  EXPECT_NEAR(std::get<double>(m["overshoot_fast_pct_estimated"]), 0.0, 1e-9);
  EXPECT_NEAR(std::get<double>(m["y_h_estimate_error_max_rad"]), 0.006, 1e-9);
  EXPECT_EQ(std::get<double>(m["tracking_truth_samples"]), 1500.0);
}

TEST(TrackingMetrics, NoLeanIsReported) {
  sc::TrackingMetrics tm(1.0, 0.5);
  for (int k = 0; k < 1500; ++k) {
    const double t = k * 0.004;
    const double y_d = t < 2.0 ? 0.0 : t < 2.5 ? 0.2 * (t - 2.0) : 0.1;
    tm.add_reference({static_cast<std::uint64_t>(std::llround(t * 1e9)), y_d, true});
    sc::BalancerSample b;
    b.stamp_ns = static_cast<std::uint64_t>(std::llround(t * 1e9));
    b.mode = sc::BalanceMetrics::kModeBalance;
    b.y_h = y_d;
    b.y_p = -0.5 * y_d;  // moves only with the ramp, not before
    tm.add_balancer(b);
  }
  sc::Metrics m;
  tm.write(m);
  EXPECT_FALSE(std::get<bool>(m["lean_before_ramp"]));
}
