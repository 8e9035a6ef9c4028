// hyq_posture_player: plays a scripted posture (config: keyframes and sways,
// see hyq/scenario/posture_script.hpp) as impedance references, stepping on
// the joint-state stamps like the balancer does (every `decimation`-th
// state). Used by scenarios that need the trunk moved without the balancer
// (estimator excitation, calibration).
#include <hyq/msgs/ImpedanceReferencePubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>

#include "hyq/model/hyq_model.hpp"
#include "hyq/runtime/posture.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/robot_model.hpp"
#include "hyq/runtime/step_loop.hpp"
#include "hyq/scenario/posture_script.hpp"

namespace {

using hyq::runtime::Config;
using hyq::runtime::Process;
using hyq::runtime::ProcessState;
namespace topic = hyq::runtime::topic;
using Vec12 = hyq::model::JointVector;

Vec12 vec12(const Config& cfg, const std::string& key) {
  const auto v = cfg.get_vector(key, 12);
  return Eigen::Map<const Vec12>(v.data());
}

std::vector<hyq::scenario::PostureKeyframe> read_keyframes(const Config& cfg) {
  std::vector<hyq::scenario::PostureKeyframe> out;
  const YAML::Node list = cfg.node("keyframes");
  if (!list) return out;
  if (!list.IsSequence()) cfg.fail("keyframes", "must be a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "keyframes[" + std::to_string(i) + "]";
    const Config k = cfg.child(where);
    hyq::scenario::PostureKeyframe kf;
    kf.t_s = k.get<double>("t");
    const auto trunk = k.get_vector("trunk", 6, std::vector<double>(6, 0.0));
    kf.trunk = Eigen::Map<const hyq::scenario::Vector6d>(trunk.data());
    for (int f = 0; f < 4; ++f) {
      const auto off =
          k.get_vector(std::string("feet.") + hyq::model::leg_name(static_cast<hyq::model::Leg>(f)), 3, {0, 0, 0});
      kf.foot_offset[f] = Eigen::Vector3d(off[0], off[1], off[2]);
    }
    const auto stance = k.get<std::vector<bool>>("stance", {true, true, true, true});
    if (stance.size() != 4) k.fail("stance", "must list 4 booleans (lf, rf, lh, rh)");
    for (int f = 0; f < 4; ++f) kf.stance[f] = stance[f];
    out.push_back(kf);
  }
  return out;
}

std::vector<hyq::scenario::PostureSway> read_sways(const Config& cfg) {
  std::vector<hyq::scenario::PostureSway> out;
  const YAML::Node list = cfg.node("sways");
  if (!list) return out;
  if (!list.IsSequence()) cfg.fail("sways", "must be a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Config s = cfg.child("sways[" + std::to_string(i) + "]");
    hyq::scenario::PostureSway w;
    w.start_s = s.get<double>("start");
    w.end_s = s.get<double>("end");
    const auto a = s.get_vector("amplitude", 6);
    w.amplitude = Eigen::Map<const hyq::scenario::Vector6d>(a.data());
    w.frequency_hz = s.get<double>("frequency_hz", w.frequency_hz);
    w.ramp_s = s.get<double>("ramp", w.ramp_s);
    out.push_back(w);
  }
  return out;
}

int run(Process& p) {
  const auto& cfg = p.config();
  auto& log = p.log();
  const std::optional<hyq::model::Model> model = hyq::runtime::load_robot_model(cfg);
  const Vec12 q_nominal = hyq::runtime::read_joint_posture(cfg, "nominal_posture");
  const Vec12 kp = vec12(cfg, "kp"), kd = vec12(cfg, "kd");
  const int decimation = cfg.get<int>("decimation", 4);
  if (decimation < 1) cfg.fail("decimation", "must be at least 1");
  const double start_after_s = cfg.get<double>("start_after_s", 0.5);
  std::optional<hyq::scenario::PostureScript> script;
  try {
    script.emplace(*model, q_nominal, read_keyframes(cfg), read_sways(cfg));
  } catch (const std::invalid_argument& e) {
    throw hyq::runtime::StartupError(cfg.origin() + ": " + e.what());
  }
  p.reject_unused_config();  // every key is read by now, before any endpoint exists
  log.info("script of {:.1f} s, starting {:.1f} s after the first joint state", script->duration(), start_after_s);

  hyq::runtime::Reader<hyq::msg::JointStatePubSubType> js_reader{
      p.reader_for<hyq::msg::JointStatePubSubType>(topic::joint_state)};
  auto ref_writer = p.make_writer<hyq::msg::ImpedanceReferencePubSubType>(topic::impedance_reference);
  auto& st = p.status();
  const auto c_ik = st.add_counter("ik_failures");
  const auto c_resets = st.add_counter("session_changes");
  st.set_state(ProcessState::waiting, "waiting for joint states");

  hyq::msg::JointState js;
  hyq::msg::ImpedanceReference ref;
  hyq::runtime::StepLoop loop(p, 0.0);  // a script: no inputs but the joint state's stamp
  std::uint64_t t0 = 0, count = 0;
  bool finished = false;
  js_reader.on_data([&] {
    while (js_reader.take(js)) {
      const std::uint64_t stamp = js.header().stamp_ns();
      const bool first = !loop.started();
      if (loop.on_session(js.header().session_id(), stamp, js.lockstep())) {
        if (!first) st.increment(c_resets);
        finished = false;
        t0 = stamp;
        count = 0;
        st.set_state(ProcessState::running, "playing");
      }
      if (count++ % static_cast<std::uint64_t>(decimation) != 0) continue;
      const std::uint64_t w0 = hyq::runtime::wall_ns();
      const double t = (static_cast<double>(stamp - t0)) * 1e-9 - start_after_s;
      const auto& s = script->evaluate(t);
      if (!s.ok) st.increment(c_ik);
      ref.mode(hyq::msg::IMPEDANCE_TRACK);
      for (int i = 0; i < 12; ++i) {
        ref.q_des()[i] = s.q_des[i];
        ref.qd_des()[i] = s.qd_des[i];
        ref.tau_ff()[i] = s.tau_ff[i];
        ref.kp()[i] = kp[i];
        ref.kd()[i] = kd[i];
      }
      for (int f = 0; f < 4; ++f) ref.stance()[f] = s.stance[f];
      ref_writer.write(ref, stamp, loop.session());
      loop.stepped(stamp, w0);
      if (!finished && t > script->duration()) {
        finished = true;
        st.set_state(ProcessState::running, "finished: holding the last keyframe");
        log.info("t = {:.3f} s: script finished", stamp * 1e-9);
      }
    }
  });
  p.wait_for_stop();
  js_reader.stop_callbacks();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hyq::runtime::run_process("hyq_posture_player", argc, argv, {}, run); }
