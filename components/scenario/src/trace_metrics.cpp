#include "hyq/scenario/trace_metrics.hpp"

#include <hyq/msgs/BalancerStatePubSubTypes.h>
#include <hyq/msgs/BaseStatePubSubTypes.h>
#include <hyq/msgs/GroundTruthPubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/MotionCommandPubSubTypes.h>

#include <cstring>
#include <set>
#include <stdexcept>

#include "hyq/mcap/reader.hpp"
#include "hyq/runtime/eigen_msg.hpp"
#include "hyq/runtime/topics.hpp"

namespace hyq::scenario {

namespace {
namespace topic = hyq::runtime::topic;
using hyq::runtime::to_quaternion;
using hyq::runtime::to_vec3;

static_assert(BalanceMetrics::kModeBalance == hyq::msg::BALANCER_BALANCE,
              "BalanceMetrics::kModeBalance is idl/BalancerState.idl's BALANCER_BALANCE");

TruthSample to_sample(const hyq::msg::GroundTruth& gt) {
  TruthSample s;
  s.stamp_ns = gt.header().stamp_ns();
  s.base_position = to_vec3(gt.base_position());
  s.base_orientation = to_quaternion(gt.base_orientation());
  s.base_linear_velocity = to_vec3(gt.base_linear_velocity());
  s.com_position = to_vec3(gt.com_position());
  for (std::size_t f = 0; f < 4; ++f) {
    s.foot_contact[f] = gt.foot_contact()[f];
    s.feet_position[f] = to_vec3(gt.feet_position(), 3 * f);
  }
  s.non_foot_contact = gt.non_foot_contact();
  s.self_contact = gt.self_contact_links() != 0;
  return s;
}

BalancerSample to_sample(const hyq::msg::BalancerState& bal) {
  BalancerSample b;
  b.stamp_ns = bal.header().stamp_ns();
  b.mode = bal.mode();
  b.stance_pair = bal.stance_pair();
  b.L = bal.L();
  b.L_dot = bal.Ld();
  b.y_p = bal.y_p();
  b.y_h = bal.y_h();
  b.y_c = bal.y_c();
  b.com_line_distance = bal.com_line_distance();
  return b;
}

EstimateSample to_sample(const hyq::msg::BaseState& est) {
  EstimateSample e;
  e.stamp_ns = est.header().stamp_ns();
  e.converged = est.converged();
  e.position = to_vec3(est.position());
  e.orientation = to_quaternion(est.orientation());
  e.linear_velocity = to_vec3(est.linear_velocity());
  e.com_position = to_vec3(est.com_position());
  for (std::size_t f = 0; f < 4; ++f) e.contact[f] = est.contact()[f];
  e.com_offset_base = to_vec3(est.com_offset());
  e.com_offset_valid = est.com_offset_valid();
  return e;
}
}  // namespace

struct TraceMetrics::Impl {
  Impl(const MetricsPlan& p, const BridgeGeometry& bridge, const std::optional<JointLimits>& l)
      : plan(p),
        limits(l),
        stand(p.settle_s, p.fall_height_m),
        estimator(p.settle_s),
        disturbance(p.force_levels, p.fall_height_m, p.steady_s),
        tracking(p.fast_ramp_max_s, p.lean_window_s),
        balance(p.balance_settle_s, p.fall_height_m),
        walk(bridge, p.fall_height_m) {}
  bool wants(const char* kind) const { return plan.kinds.count(kind) > 0; }
  void read(const std::string& path);

  MetricsPlan plan;
  std::optional<JointLimits> limits;
  StandMetrics stand;
  EstimatorMetrics estimator;
  DisturbanceMetrics disturbance;
  TrackingMetrics tracking;
  BalanceMetrics balance;
  WalkMetrics walk;
};

void TraceMetrics::Impl::read(const std::string& path) {
  hyq::mcap::Reader reader(path);
  const auto* ch = reader.find_channel(topic::ground_truth.name);
  if (!ch) throw std::runtime_error(path + ": no ground truth");
  const auto* ch_est = reader.find_channel(topic::base_state.name);
  if (wants("estimator") && !ch_est) throw std::runtime_error(path + ": no estimator base state");
  const auto* ch_bal = reader.find_channel(topic::balancer_state.name);
  const auto* ch_mc = reader.find_channel(topic::motion_command.name);
  const auto* ch_js = wants("walk") ? reader.find_channel(topic::joint_state.name) : nullptr;
  if (ch_js && limits) walk.set_joint_limits(*limits);
  const bool want_mc = wants("tracking") || wants("walk");
  if (want_mc && !ch_mc) throw std::runtime_error(path + ": no motion command");
  const bool want_bal = wants("balance") || wants("disturbance") || wants("tracking") || wants("walk");
  if (want_bal && !ch_bal) throw std::runtime_error(path + ": no balancer state");

  std::set<std::uint16_t> ids{ch->id};
  if (ch_est && wants("estimator")) ids.insert(ch_est->id);
  if (ch_bal && want_bal) ids.insert(ch_bal->id);
  if (ch_mc && want_mc) ids.insert(ch_mc->id);
  if (ch_js) ids.insert(ch_js->id);

  hyq::msg::GroundTruthPubSubType gt_type;
  hyq::msg::GroundTruth gt;
  hyq::msg::BalancerStatePubSubType bal_type;
  hyq::msg::BalancerState bal;
  hyq::msg::JointStatePubSubType js_type;
  hyq::msg::JointState js;
  hyq::msg::MotionCommandPubSubType mc_type;
  hyq::msg::MotionCommand mc;
  hyq::msg::BaseStatePubSubType est_type;
  hyq::msg::BaseState est;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(1 << 16);
  reader.read_messages(
      [&](const hyq::mcap::MessageView& msg) {
        if (msg.size > payload.max_size) return;
        std::memcpy(payload.data, msg.data, msg.size);
        payload.length = static_cast<std::uint32_t>(msg.size);
        payload.pos = 0;
        if (msg.channel->id == ch->id) {
          if (!gt_type.deserialize(&payload, &gt)) return;
          const TruthSample s = to_sample(gt);
          stand.add(s);
          if (wants("estimator")) estimator.add_truth(s);
          if (wants("balance")) balance.add_truth(s);
          if (wants("disturbance")) disturbance.add_truth(s);
          if (wants("walk")) walk.add_truth(s);
          if (wants("tracking")) tracking.add_truth(s);
        } else if (ch_bal && msg.channel->id == ch_bal->id) {
          if (!bal_type.deserialize(&payload, &bal)) return;
          const BalancerSample b = to_sample(bal);
          balance.add_balancer(b);
          disturbance.add_balancer(b);
          tracking.add_balancer(b);
          walk.add_balancer(b);
        } else if (ch_js && msg.channel->id == ch_js->id) {
          if (!js_type.deserialize(&payload, &js)) return;
          JointSample j;
          j.stamp_ns = js.header().stamp_ns();
          for (int i = 0; i < 12; ++i) j.q[i] = js.q()[i];
          walk.add_joints(j);
        } else if (ch_mc && msg.channel->id == ch_mc->id) {
          if (!mc_type.deserialize(&payload, &mc)) return;
          tracking.add_reference({mc.header().stamp_ns(), mc.y_h_preview()[0],
                                  mc.stance_pair() != hyq::msg::STANCE_NONE && mc.y_h_preview_len() > 0});
          walk.add_mode({mc.header().stamp_ns(), mc.mode()});
        } else {
          if (!est_type.deserialize(&payload, &est)) return;
          estimator.add_estimate(to_sample(est));
        }
      },
      &ids);
}

TraceMetrics::TraceMetrics(const MetricsPlan& plan, const BridgeGeometry& bridge,
                           const std::optional<JointLimits>& limits)
    : impl_(std::make_unique<Impl>(plan, bridge, limits)) {}
TraceMetrics::~TraceMetrics() = default;

void TraceMetrics::read(const std::string& trace_path) { impl_->read(trace_path); }

void TraceMetrics::write(Metrics& m) const {
  const Impl& i = *impl_;
  i.stand.write(m);
  if (i.wants("estimator")) i.estimator.write(m);
  if (i.wants("balance")) i.balance.write(m);
  if (i.wants("disturbance")) i.disturbance.write(m);
  if (i.wants("tracking")) i.tracking.write(m);
  if (i.wants("walk")) i.walk.write(m);
}

std::uint64_t TraceMetrics::last_stamp_ns() const { return impl_->stand.last_stamp_ns(); }

}  // namespace hyq::scenario
