// hyq_joint_impedance: runs the joint-impedance law on every joint state
// (data-driven: the state's stamp is the clock) and answers it with a torque
// command stamped like the state.
#include <hyq/msgs/ImpedanceReferencePubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/TorqueCommandPubSubTypes.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>
#include <utility>

#include "hyq/joint_impedance/joint_impedance.hpp"
#include "hyq/model/hyq_model.hpp"
#include "hyq/runtime/eigen_msg.hpp"
#include "hyq/runtime/posture.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/robot_model.hpp"
#include "hyq/runtime/step_loop.hpp"
#include "hyq/runtime/validate.hpp"

namespace {

using hyq::joint_impedance::Vec12;
using hyq::runtime::Process;
using hyq::runtime::ProcessState;
using hyq::runtime::to_vector;
namespace topic = hyq::runtime::topic;

Vec12 vec12(const hyq::runtime::Config& cfg, const std::string& key) {
  const auto v = cfg.get_vector(key, 12);
  return Eigen::Map<const Vec12>(v.data());
}

std::uint64_t seconds_to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

bool to_reference(const hyq::msg::ImpedanceReference& m, hyq::joint_impedance::Reference& ref) {
  ref.stamp_ns = m.header().stamp_ns();
  ref.session_id = m.header().session_id();
  ref.q_des = to_vector<12>(m.q_des());
  ref.qd_des = to_vector<12>(m.qd_des());
  ref.tau_ff = to_vector<12>(m.tau_ff());
  ref.kp = to_vector<12>(m.kp());
  ref.kd = to_vector<12>(m.kd());
  for (int f = 0; f < 4; ++f) ref.stance[f] = m.stance()[f];
  return true;  // the law judges the values (JointImpedance::offer)
}

hyq::joint_impedance::Params read_params(const hyq::runtime::Config& cfg, const hyq::model::Model& model) {
  hyq::joint_impedance::Params params;
  params.limits.lower = model.lower_limits();
  params.limits.upper = model.upper_limits();
  params.limits.effort = model.effort_limits();
  params.q_stand = hyq::runtime::read_joint_posture(cfg, "standing_posture");
  params.kp_default = vec12(cfg, "kp_default");
  params.kd_default = vec12(cfg, "kd_default");
  params.kp_max = cfg.get<double>("kp_max", params.kp_max);
  params.kd_max = cfg.get<double>("kd_max", params.kd_max);
  params.q_margin = cfg.get<double>("q_margin", params.q_margin);
  params.stale_after_ns = static_cast<std::uint64_t>(cfg.get<double>("stale_after_s", 0.02) * 1e9);
  params.fallback_after_ns = static_cast<std::uint64_t>(cfg.get<double>("fallback_after_s", 0.5) * 1e9);
  params.fallback_ramp_s = cfg.get<double>("fallback_ramp_s", 1.0);
  if ((params.q_stand.array() < params.limits.lower.array()).any() ||
      (params.q_stand.array() > params.limits.upper.array()).any())
    cfg.fail("standing_posture", "is outside the URDF's joint limits");
  if ((params.kp_default.array() < 0).any() || (params.kd_default.array() < 0).any())
    cfg.fail("kp_default", "gains must not be negative");
  return params;
}

int run(Process& p) {
  const auto& cfg = p.config();
  auto& log = p.log();
  const std::optional<hyq::model::Model> model = hyq::runtime::load_robot_model(cfg);
  hyq::model::Data data(*model);

  hyq::joint_impedance::JointImpedance law(read_params(cfg, *model));

  // Gravity compensation from the model as feedforward of the standing and
  // hold postures: the robot's weight carried by the stance feet (the last
  // reference's, else the configured ones). The trunk is taken as level: the
  // 1 kHz loop steps on the joint state alone (deterministic in lockstep, no
  // second input on its critical path); a tilt of a few degrees changes
  // these torques by a few percent. References bring their own feedforward.
  const bool gravity_compensation = cfg.get<bool>("gravity_compensation", true);
  hyq::model::StanceSet stance_default{};
  {
    const auto v = cfg.get<std::vector<bool>>("stance_feet", {true, true, true, true});
    if (v.size() != 4) cfg.fail("stance_feet", "must list 4 booleans (lf, rf, lh, rh)");
    for (int i = 0; i < 4; ++i) stance_default[i] = v[i];
  }
  hyq::model::StanceSet stance = stance_default;
  hyq::model::GravityCompensation gc;
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();

  // Reference timing: an input stamped s applies from the state s + delay on
  // (hyq/runtime/step_loop.hpp), deterministic whatever the delivery order.
  const double ref_delay_s = cfg.get<double>("reference_timing.delay_s", 0.001);
  const double ref_period_s = cfg.get<double>("reference_timing.period_s", 0.004);
  const double ref_wait_s = cfg.get<double>("reference_timing.lockstep_wait_s", 0.2);
  if (ref_delay_s < 0 || ref_delay_s > 0.02) cfg.fail("reference_timing.delay_s", "must be within [0, 0.02] s");
  if (!(ref_period_s > 0)) cfg.fail("reference_timing.period_s", "must be positive");
  if (ref_wait_s < 0) cfg.fail("reference_timing.lockstep_wait_s", "must not be negative");

  p.reject_unused_config();  // every key is read by now, before any endpoint exists
  auto& st = p.status();
  struct Counters {
    hyq::runtime::StatusBoard::CounterId nan, range, stale, session, bad_state, refs;
  };
  const auto count = st.add_counters<Counters>({"rejected_nan", "rejected_out_of_range", "rejected_stale",
                                                "rejected_session", "rejected_joint_state", "references"});

  hyq::runtime::Reader<hyq::msg::JointStatePubSubType> js_reader{
      p.reader_for<hyq::msg::JointStatePubSubType>(topic::joint_state)};
  hyq::runtime::StepLoop loop(p, ref_wait_s);
  hyq::runtime::ScheduledInput<hyq::msg::ImpedanceReferencePubSubType, hyq::joint_impedance::Reference> references(
      "impedance reference", p, topic::impedance_reference, seconds_to_ns(ref_delay_s), seconds_to_ns(ref_period_s),
      to_reference, count.session);
  loop.add(references);
  auto cmd_writer = p.make_writer<hyq::msg::TorqueCommandPubSubType>(topic::torque_command);

  hyq::msg::JointState js;
  hyq::msg::TorqueCommand cmd;
  hyq::joint_impedance::Reference due;
  hyq::joint_impedance::Source last_source = hyq::joint_impedance::Source::standing;
  st.set_state(ProcessState::waiting, "waiting for joint states");
  bool running = false;

  // Each joint state is answered in the thread that delivered it. In real
  // time only the newest wants an answer: states that came meanwhile (after
  // a stall) supersede the one taken. Lockstep answers each.
  hyq::msg::JointState js_newer;
  js_reader.on_data([&] {
    while (js_reader.take(js)) {
      while (!js.lockstep() && js_reader.take(js_newer)) std::swap(js, js_newer);
      const std::uint64_t t0 = hyq::runtime::wall_ns();
      const Vec12 q = to_vector<12>(js.q()), qd = to_vector<12>(js.qd());
      if (!q.allFinite() || !qd.allFinite()) {
        st.increment(count.bad_state);
        continue;
      }
      const std::uint64_t stamp = js.header().stamp_ns(), session = js.header().session_id();
      loop.on_session(session, stamp, js.lockstep());  // a swapped backend: its own timeline
      // Lockstep: the robot waits for this answer, so wait for a reference that is due.
      loop.gather(stamp, js.lockstep());
      while (references.pop_due(stamp, due)) {
        using V = hyq::joint_impedance::Verdict;
        switch (law.offer(due, stamp, session)) {
          case V::ok:
            st.increment(count.refs);
            stance = due.stance;
            break;
          case V::not_finite:
            st.increment(count.nan);
            break;
          case V::out_of_range:
            st.increment(count.range);
            break;
          case V::stale:
            st.increment(count.stale);
            break;
          case V::wrong_session:
            st.increment(count.session);
            break;
        }
      }
      Vec12 gravity_ff = Vec12::Zero();
      if (gravity_compensation) {
        if (!law.has_reference()) stance = stance_default;
        hyq::model::compute_gravity_compensation(
            *model, data, hyq::model::make_configuration(Eigen::Vector3d::Zero(), level, q), stance, gc);
        gravity_ff = gc.tau;
      }
      const Vec12& tau = law.step(stamp, session, q, qd, gravity_ff);
      hyq::runtime::put(cmd.tau(), tau);
      cmd_writer.write(cmd, stamp, session);
      loop.stepped(stamp, t0);
      if (!running || law.source() != last_source) {
        running = true;
        last_source = law.source();
        st.set_state(ProcessState::running, hyq::joint_impedance::to_string(last_source));
        log.info("t = {:.3f} s: {}", stamp * 1e-9, hyq::joint_impedance::to_string(last_source));
      }
    }
  });
  p.wait_for_stop();
  js_reader.stop_callbacks();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hyq::runtime::run_process("hyq_joint_impedance", argc, argv, {}, run); }
