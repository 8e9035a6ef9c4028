// hyq_motion_generator: plays the motion's phases (config `phases`, see
// hyq/motion_generator/motion_generator.hpp) or walks along a line (config
// `walk`, hyq/motion_generator/line_walk.hpp), and answers each balancer state
// with a motion command stamped like it; the posture comes from the
// estimator's base state and the joint state of that stamp.
#include <hyq/msgs/BalancerStatePubSubTypes.h>
#include <hyq/msgs/BaseStatePubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <hyq/msgs/MotionCommandPubSubTypes.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <mutex>
#include <optional>

#include "hyq/model/hyq_model.hpp"
#include "hyq/motion_generator/line_walk.hpp"
#include "hyq/motion_generator/motion_generator.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/robot_model.hpp"
#include "hyq/runtime/step_loop.hpp"
#include "motion_generator_io.hpp"

namespace {

using hyq::runtime::Process;
using hyq::runtime::ProcessState;
namespace topic = hyq::runtime::topic;
namespace mg = hyq::motion_generator;
namespace io = hyq::motion_generator::io;
namespace hl = hyq::support_line;
namespace hm = hyq::model;

// "MoveAlongLine RF_LH (travelled 0.400000 m)": the phase, for the status and the log.
std::string describe(const mg::MotionOutput& m, const mg::LineWalk* walk) {
  return (walk ? std::string(mg::to_string(walk->mode())) : std::string(mg::to_string(m.kind))) +
         (m.balancing ? std::string(" ") + hl::to_string(m.pair) : "") +
         (walk ? " (travelled " + std::to_string(walk->travelled_m()) + " m)" : "");
}

void log_footholds(spdlog::logger& log, const mg::LineWalk& walk) {
  const auto& f = walk.footholds();
  log.info("footholds (world): ({:.4f}, {:.4f}, {:.4f}) ({:.4f}, {:.4f}, {:.4f})", f[0].x(), f[0].y(), f[0].z(),
           f[1].x(), f[1].y(), f[1].z());
}

// One of the two motion sources: the scripted phases or the line walk.
void read_motion_source(const hyq::runtime::Config& cfg, const hm::Model& model,
                        std::optional<mg::MotionGenerator>& gen, std::optional<mg::LineWalk>& walk) {
  mg::MotionParams params;
  params.preview_dt_s = cfg.get<double>("preview.dt_s", params.preview_dt_s);
  params.preview_samples = cfg.get<int>("preview.samples", params.preview_samples);
  if (cfg.has("walk") == cfg.has("phases")) cfg.fail("walk", "give either `phases` or `walk`");
  try {
    if (cfg.has("walk"))
      walk.emplace(model, io::read_walk(cfg), params);
    else
      gen.emplace(model, io::read_phases(cfg), params);
  } catch (const std::invalid_argument& e) {
    throw hyq::runtime::StartupError(cfg.origin() + ": " + e.what());
  }
}

int run(Process& p) {
  const auto& cfg = p.config();
  auto& log = p.log();
  const std::optional<hm::Model> model = hyq::runtime::load_robot_model(cfg);
  std::optional<mg::MotionGenerator> gen;
  std::optional<mg::LineWalk> walk;
  read_motion_source(cfg, *model, gen, walk);

  const double lockstep_wait_s = cfg.get<double>("lockstep_wait_s", 0.2);
  if (lockstep_wait_s < 0) cfg.fail("lockstep_wait_s", "must not be negative");
  p.reject_unused_config();  // every key is read by now, before any endpoint exists
  hyq::runtime::Reader<hyq::msg::BalancerStatePubSubType> state_reader{
      p.reader_for<hyq::msg::BalancerStatePubSubType>(topic::balancer_state)};
  auto writer = p.make_writer<hyq::msg::MotionCommandPubSubType>(topic::motion_command);
  auto& st = p.status();
  struct Counters {
    hyq::runtime::StatusBoard::CounterId mismatch, ik, phase, walk_steps, walk_timeouts, walk_align_clamped, repeated,
        early_dropped;
  };
  const auto count =
      st.add_counters<Counters>({"state_stamp_mismatch", "ik_failures", "phase", "walk_steps", "walk_event_timeouts",
                                 "walk_align_clamped", "repeated_commands", "early_inputs_dropped"});
  st.set_state(ProcessState::waiting, "waiting for the balancer");

  // Each balancer state is answered with the base and joint states of its
  // stamp: in lockstep they are waited for, so the walk sees the same inputs
  // whatever the delivery timing. This process lags the balancer, so the
  // states of the balancer's next step may already be here: they wait.
  hyq::runtime::StepLoop loop(p, lockstep_wait_s);
  hyq::runtime::StampedInput<hyq::msg::BaseStatePubSubType> base_state("base state", p, topic::base_state,
                                                                       count.early_dropped);
  hyq::runtime::StampedInput<hyq::msg::JointStatePubSubType> joint_state("joint state", p, topic::joint_state,
                                                                         count.early_dropped);
  loop.add(base_state);
  loop.add(joint_state);

  hyq::msg::BalancerState bstate;
  hyq::msg::MotionCommand cmd;
  bool lockstep = false;
  int last_phase = -1;
  mg::WalkInput in;  // a MotionInput with the walk's extra inputs
  std::optional<std::uint64_t> t0;

  // Every balancer state is answered: until the estimator has first
  // converged with "no stance" (the balancer holds the posture), so that in
  // lockstep the balancer knows a command answers each of its states from
  // the first one on.
  auto write_idle = [&](std::uint64_t stamp) {
    cmd = hyq::msg::MotionCommand{};
    cmd.mode(hyq::msg::MOTION_FULL_STANCE);
    cmd.stance_pair(hyq::msg::STANCE_NONE);
    writer.write(cmd, stamp, loop.session());
  };
  state_reader.on_data([&] {
    while (state_reader.take(bstate)) {
      const std::uint64_t stamp = bstate.header().stamp_ns();
      loop.on_session(bstate.header().session_id(), stamp, lockstep);
      loop.take(stamp);
      if (joint_state.has()) lockstep = joint_state.latest().lockstep();
      loop.wait_due(stamp, lockstep);
      const bool have_bs = base_state.has(), have_js = joint_state.has();
      const hyq::msg::BaseState& bs = base_state.latest();
      const hyq::msg::JointState& js = joint_state.latest();
      if (!have_bs || !have_js || !bs.converged()) {
        if (!t0) {
          write_idle(stamp);
        } else {
          // inputs lost mid-motion (an estimator re-initialising or swapped):
          // the last command again, so the balancer repeats its last
          // reference rather than drop to full stance with legs in the air
          writer.write(cmd, stamp, loop.session());
          st.increment(count.repeated);
        }
        continue;
      }
      if (bs.header().stamp_ns() != stamp || js.header().stamp_ns() != stamp) st.increment(count.mismatch);
      const std::uint64_t w0 = hyq::runtime::wall_ns();
      if (!t0) t0 = stamp;
      in.t_s = static_cast<double>(stamp - *t0) * 1e-9;
      io::fill_posture(bs, js, in);
      const mg::MotionOutput* out = nullptr;
      if (walk) {
        io::fill_walk_inputs(bs, bstate, in);
        out = &walk->step(in);
        const mg::WalkCounters& wc = walk->counters();
        st.set(count.walk_steps, wc.steps);
        st.set(count.walk_timeouts, wc.balanced_timeouts + wc.position_timeouts + wc.touch_down_timeouts);
        st.set(count.walk_align_clamped, wc.align_clamped);
      } else {
        out = &gen->step(in);
      }
      const mg::MotionOutput& m = *out;
      if (m.ik_failed) st.increment(count.ik);
      io::fill_command(m, cmd);
      writer.write(cmd, stamp, loop.session());
      loop.stepped(stamp, w0);
      if (m.phase != last_phase) {
        last_phase = m.phase;
        st.set(count.phase, static_cast<std::uint64_t>(m.phase));
        const std::string detail = describe(m, walk ? &*walk : nullptr);
        st.set_state(ProcessState::running, detail);
        log.info("t = {:.3f} s: phase {} {}", stamp * 1e-9, m.phase, detail);
        if (walk && walk->mode() == mg::WalkMode::LineIntersection) log_footholds(log, *walk);
      }
    }
  });
  p.wait_for_stop();
  state_reader.stop_callbacks();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hyq::runtime::run_process("hyq_motion_generator", argc, argv, {}, run); }
