// hyq_estimator: the state estimator process. Pairs each joint state with the
// IMU sample of the same stamp, steps the estimator library on it and
// publishes hyq/estimator/base_state with that stamp. A new backend session
// id (a swapped robot) re-initialises the filter.
#include <hyq/msgs/BaseStatePubSubTypes.h>
#include <hyq/msgs/ImuPubSubTypes.h>
#include <hyq/msgs/JointStatePubSubTypes.h>
#include <spdlog/spdlog.h>

#include <array>
#include <filesystem>
#include <mutex>
#include <optional>
#include <vector>

#include "estimator_io.hpp"
#include "hyq/estimator/estimator.hpp"
#include "hyq/model/hyq_model.hpp"
#include "hyq/runtime/process.hpp"
#include "hyq/runtime/robot_model.hpp"
#include "hyq/runtime/stamp_pairing.hpp"
#include "hyq/runtime/step_loop.hpp"

namespace {

using hyq::runtime::Process;
using hyq::runtime::ProcessState;
namespace topic = hyq::runtime::topic;
using Vec12 = hyq::model::JointVector;

namespace io = hyq::estimator::io;

int run(Process& p) {
  const auto& cfg = p.config();
  auto& log = p.log();
  const std::optional<hyq::model::Model> model = hyq::runtime::load_robot_model(cfg);
  hyq::estimator::Estimator estimator(*model, io::read_params(cfg));

  p.reject_unused_config();  // every key is read by now, before any endpoint exists
  hyq::runtime::Reader<hyq::msg::JointStatePubSubType> js_reader{
      p.reader_for<hyq::msg::JointStatePubSubType>(topic::joint_state, "stream.reader")};
  hyq::runtime::Reader<hyq::msg::ImuPubSubType> imu_reader{
      p.reader_for<hyq::msg::ImuPubSubType>(topic::imu, "stream.reader")};
  auto writer = p.make_writer<hyq::msg::BaseStatePubSubType>(topic::base_state);

  auto& st = p.status();
  hyq::runtime::StepLoop loop(p, 0.0);  // no inputs to wait for: the pair is the step
  struct Counters {
    hyq::runtime::StatusBoard::CounterId rejected, unpaired, resets, converged, gaps, repeats;
  };
  const auto count = st.add_counters<Counters>(
      {"rejected_input", "unpaired_samples", "session_changes", "converged", "stream_gaps", "repeated_samples"});
  bool have_stepped = false;
  std::uint64_t last_stepped = 0;
  st.set_state(ProcessState::waiting, "waiting for joint states and IMU");

  // The two topics arrive in their own delivery threads; each callback takes
  // only from its own reader, then pairs under `mutex` (never taking from a
  // reader while holding it: Fast DDS calls listeners under the reader's lock).
  std::mutex mutex;
  hyq::msg::JointState js_in, js;
  hyq::msg::Imu imu_in, imu;
  bool converged = false;
  hyq::estimator::EstimatorInput in;
  hyq::msg::BaseState out;

  auto estimate_pair = [&] {  // under mutex; js and imu share a stamp
    const std::uint64_t t0 = hyq::runtime::wall_ns();
    const std::uint64_t stamp = js.header().stamp_ns();
    const bool first = !loop.started();
    const std::uint64_t previous_session = loop.session();
    if (loop.on_session(js.header().session_id(), stamp, js.lockstep())) {
      if (!first) {
        st.increment(count.resets);
        log.warn("t = {:.3f} s: backend session {:016x} -> {:016x}: re-initialising", stamp * 1e-9, previous_session,
                 js.header().session_id());
      }
      estimator.reset();
      converged = false;
      have_stepped = false;
    }
    // a backend sends its first state again until a controller answers: a
    // repeat of a stamp already stepped is not new input
    if (have_stepped && stamp <= last_stepped) {
      st.increment(count.repeats);
      return;
    }
    io::fill_input(js, imu, in);
    auto verdict = estimator.step(in);
    if (verdict != hyq::estimator::StepVerdict::Ok &&
        estimator.last_reject_reason() == hyq::estimator::RejectReason::DtTooLarge) {
      // a gap in the robot's stream (paused backend, lost samples): start afresh
      st.increment(count.gaps);
      log.warn("t = {:.3f} s: a gap in the joint states; re-initialising", stamp * 1e-9);
      estimator.reset();
      converged = false;
      verdict = estimator.step(in);
    }
    if (verdict != hyq::estimator::StepVerdict::Ok) {
      st.increment(count.rejected);
      return;
    }
    have_stepped = true;
    last_stepped = stamp;
    const auto& e = estimator.output();
    io::fill_base_state(e, out);
    writer.write(out, stamp, loop.session());
    loop.stepped(stamp, t0);
    if (e.converged != converged) {
      converged = e.converged;
      if (converged) st.increment(count.converged);
      st.set_state(ProcessState::running, converged ? "converged" : "converging");
      log.info("t = {:.3f} s: {}", stamp * 1e-9, converged ? "converged" : "not converged");
    }
  };
  // Both topics are taken up to this stamp, and its estimate is out: a
  // lockstep backend ends a run once its followers have read its last state.
  auto step_pair = [&] {
    estimate_pair();
    p.report_progress(js.header().stamp_ns(), loop.session());
  };
  // One topic's delivery thread may run ahead of the other's by up to the
  // writers' history (1000 samples in config/dds/hyq_qos*.xml): in lockstep a
  // reliable writer waits for this reader, so nothing is lost if a whole
  // history's worth can wait for its partner.
  hyq::runtime::StampPairer<hyq::msg::JointState, hyq::msg::Imu> pairer(1024);
  // A sample completes a pair or waits for its partner.
  auto on_sample = [&](bool paired) {
    if (paired) step_pair();
    st.set(count.unpaired, pairer.unpaired());
  };
  js_reader.on_data([&] {
    while (js_reader.take(js_in)) {
      std::lock_guard<std::mutex> lock(mutex);
      const bool paired = pairer.offer_first(js_in, imu);
      if (paired) js = js_in;
      on_sample(paired);
    }
  });
  imu_reader.on_data([&] {
    while (imu_reader.take(imu_in)) {
      std::lock_guard<std::mutex> lock(mutex);
      const bool paired = pairer.offer_second(imu_in, js);
      if (paired) imu = imu_in;
      on_sample(paired);
    }
  });
  p.wait_for_stop();
  js_reader.stop_callbacks();
  imu_reader.stop_callbacks();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hyq::runtime::run_process("hyq_estimator", argc, argv, {}, run); }
