#pragma once
// The readers a lockstep backend waits for: every process that reports on
// hyq/system/lockstep_progress how far it has read (Process::report_progress).
// The backend steps on only while no follower of its session is further
// behind than a lag that its writers' history covers, so a follower that is
// starved of CPU loses nothing and computes what it would on an idle
// machine. Plain bookkeeping: no DDS, no clock.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hyq::runtime {

class LockstepFollowers {
 public:
  using Key = std::array<std::uint8_t, 16>;  // the reporting writer (its DDS instance handle)
  // The stamp a follower reports when it leaves cleanly: never wait for it again.
  static constexpr std::uint64_t kLeft = ~std::uint64_t{0};

  struct Follower {
    Key key{};
    std::string name;
    std::uint64_t session = 0;
    std::uint64_t stamp_ns = 0;
    std::uint64_t reported_at_ns = 0;  ///< the caller's clock when it last reported
  };

  // A follower's newest report, received at `now_ns` (the caller's wall
  // clock); a report of kLeft removes it.
  void report(const Key& key, std::string_view name, std::uint64_t session, std::uint64_t stamp_ns,
              std::uint64_t now_ns) {
    for (auto it = followers_.begin(); it != followers_.end(); ++it) {
      if (it->key != key) continue;
      if (stamp_ns == kLeft) {
        followers_.erase(it);
      } else {
        it->session = session;
        it->stamp_ns = stamp_ns;
        it->reported_at_ns = now_ns;
      }
      return;
    }
    if (stamp_ns != kLeft) followers_.push_back({key, std::string(name), session, stamp_ns, now_ns});
  }

  // The first follower of `session` whose newest state is more than lag_ns
  // older than stamp_ns; nullptr if none is. Followers of another session
  // (a previous backend's) are not waited for until they report on this one.
  const Follower* behind(std::uint64_t stamp_ns, std::uint64_t session, std::uint64_t lag_ns) const {
    for (const auto& f : followers_)
      if (f.session == session && f.stamp_ns + lag_ns < stamp_ns) return &f;
    return nullptr;
  }

  // Stops waiting for a follower (gone without leaving: it has not reported
  // within the backend's patience) until it reports again.
  void forget(const Key& key) {
    for (auto it = followers_.begin(); it != followers_.end(); ++it)
      if (it->key == key) {
        followers_.erase(it);
        return;
      }
  }

  std::size_t size() const { return followers_.size(); }

 private:
  std::vector<Follower> followers_;
};

}  // namespace hyq::runtime
