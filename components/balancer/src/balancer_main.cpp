// hyq_balancer: the balance controller process (paper §III-IV). Steps every
// `period_s` of robot time on the joint-state stamps (250 Hz), with the
// estimator's base state of the same stamp and the motion command due then
// (hyq/runtime/input_schedule.hpp); publishes the impedance reference and the
// balancer state stamped like the joint state. Without a motion command, or
// when it says full stance, it holds the posture it had on entering full
// stance over four feet with gravity compensation; on a stance pair it
// balances (hyq/balancer/balancer.hpp). A posture that cannot balance is
// refused (mode REFUSED: the measured posture is held), never divided by.
#include <hyq/msgs/BalancerStatePubSubTypes.h>
#include <hyq/msgs/BaseStatePubSubTypes.h>
#include <hyq/msgs/ImpedanceReferencePubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/MotionCommandPubSubTypes.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "balancer_io.hpp"
#include "hyq/balancer/balance_cycle.hpp"
#include "hyq/model/hyq_model.hpp"
#include "hyq/runtime/eigen_msg.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/robot_model.hpp"
#include "hyq/runtime/step_loop.hpp"

namespace {

using hyq::runtime::Process;
using hyq::runtime::ProcessState;
namespace topic = hyq::runtime::topic;
namespace hb = hyq::balancer;
namespace hm = hyq::model;
using Vec12 = hm::JointVector;

using hyq::runtime::to_vector;
using namespace hyq::balancer::io;
int run(Process& p) {
  const auto& cfg = p.config();
  auto& log = p.log();
  const std::optional<hm::Model> model = hyq::runtime::load_robot_model(cfg);
  const auto ns = [](double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); };
  const std::uint64_t period_ns = ns(cfg.get<double>("period_s", 0.004));
  if (period_ns == 0) cfg.fail("period_s", "must be positive");
  hb::BalanceCycle cycle(*model, read_params(cfg), period_ns);
  const std::uint64_t max_base_state_age_ns = ns(cfg.get<double>("max_base_state_age_s", 0.005));
  const double lockstep_wait_s = cfg.get<double>("lockstep_wait_s", 0.2);
  const double qd_filter_hz = cfg.get<double>("joint_velocity_filter_hz", 20.0);
  if (qd_filter_hz < 0) cfg.fail("joint_velocity_filter_hz", "must not be negative");
  hb::JointRateFilter rate_filter(qd_filter_hz);
  const std::uint64_t command_delay_ns = ns(cfg.get<double>("motion_command.delay_s", 0.001));
  const std::uint64_t command_period_ns = ns(cfg.get<double>("motion_command.period_s", 0.004));

  p.reject_unused_config();  // every key is read by now, before any endpoint exists
  auto ref_writer = p.make_writer<hyq::msg::ImpedanceReferencePubSubType>(topic::impedance_reference);
  auto state_writer = p.make_writer<hyq::msg::BalancerStatePubSubType>(topic::balancer_state);
  auto& st = p.status();
  struct Counters {
    hyq::runtime::StatusBoard::CounterId refused, saturated, q_saturated, bad_js, bad_mc, no_bs, unconverged, repeated;
  };
  const auto count = st.add_counters<Counters>({"refused_steps", "tau_ff_saturated_steps", "q_vip_saturated_steps",
                                                "rejected_joint_state", "rejected_motion_command", "missing_base_state",
                                                "estimator_not_converged", "repeated_references"});
  st.set_state(ProcessState::waiting, "waiting for joint states");

  // Each step: the base state of its stamp and the motion command due then.
  hyq::runtime::Reader<hyq::msg::JointStatePubSubType> js_reader{
      p.reader_for<hyq::msg::JointStatePubSubType>(topic::joint_state)};
  hyq::runtime::StepLoop loop(p, lockstep_wait_s, period_ns);
  hyq::runtime::StampedInput<hyq::msg::BaseStatePubSubType> base_state("base state", p, topic::base_state, {});
  hyq::runtime::ScheduledInput<hyq::msg::MotionCommandPubSubType, Command> commands(
      "motion command", p, topic::motion_command, command_delay_ns, command_period_ns, to_command, count.bad_mc);
  loop.add(base_state);
  loop.add(commands);

  hyq::msg::JointState js;
  hyq::msg::ImpedanceReference ref;
  hyq::msg::BalancerState state;
  Command due;
  hb::CycleCommand command;
  js_reader.on_data([&] {
    while (js_reader.take(js)) {
      const std::uint64_t stamp = js.header().stamp_ns();
      const Vec12 q = to_vector<12>(js.q()), qd = to_vector<12>(js.qd());
      if (!q.allFinite() || !qd.allFinite()) {
        st.increment(count.bad_js);
        continue;
      }
      // the rate filter runs on every joint state
      const Vec12& qd_filtered = rate_filter.update(stamp, qd, js.header().session_id() != loop.session());
      if (loop.on_session(js.header().session_id(), stamp, js.lockstep())) {
        // a new backend: its own timeline; hold what it measures
        command = hb::CycleCommand{};
        cycle.reset();
      }
      if (!loop.step_due(stamp)) continue;
      const std::uint64_t t0 = hyq::runtime::wall_ns();
      loop.gather(stamp, js.lockstep());
      while (commands.pop_due(stamp, due)) command = to_cycle_command(due);
      const bool have_bs = base_state.has();
      const hyq::msg::BaseState& bs = base_state.latest();
      const bool fresh = have_bs && bs.header().stamp_ns() + max_base_state_age_ns >= stamp;
      if (!fresh)
        st.increment(count.no_bs);
      else if (!bs.converged())
        st.increment(count.unconverged);

      const hb::CycleOutput& c = cycle.step(stamp, q, rate_filter.enabled() ? qd_filtered : qd,
                                            to_base_state(bs, fresh && bs.converged()), command);
      if (c.repeat_last) {
        // balancing, but no fresh base state (a stalled estimator): the last
        // reference again, re-stamped, rather than a posture of another mode
        ref.header().stamp_ns(stamp);
        ref_writer.write(ref);
        state.header().stamp_ns(stamp);
        state_writer.write(state);
        st.increment(count.repeated);
        continue;
      }
      if (c.balancer && c.balancer->tau_ff_saturated) st.increment(count.saturated);
      if (c.balancer && c.balancer->q_vip_saturated) st.increment(count.q_saturated);
      if (c.mode == hb::CycleMode::refused) st.increment(count.refused);
      if (c.mode_changed) {
        const std::string detail = hb::describe(c);
        st.set_state(c.mode == hb::CycleMode::refused ? ProcessState::degraded : ProcessState::running, detail);
        log.info("t = {:.3f} s: {}", stamp * 1e-9, detail);
      }
      fill_reference(c, ref);
      ref_writer.write(ref, stamp, loop.session());
      fill_state(c, state);
      state_writer.write(state, stamp, loop.session());
      loop.stepped(stamp, t0);
    }
  });
  p.wait_for_stop();
  js_reader.stop_callbacks();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hyq::runtime::run_process("hyq_balancer", argc, argv, {}, run); }
