#pragma once
// Pairs the samples of two streams by stamp (and backend session): the
// joint state and the IMU of one robot state, which come in their own
// delivery threads and may interleave. An unmatched sample waits for its
// partner; when a pair completes, the older unmatched samples of both
// streams can never pair any more and are dropped (counted in unpaired()).
// A full side drops its oldest. Pairs come out in the order they complete.
// Plain C++ over any message with header().stamp_ns() and
// header().session_id(); the storage is allocated once, at construction.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hyq::runtime {

template <class A, class B>
class StampPairer {
 public:
  explicit StampPairer(std::size_t capacity) : a_(capacity), b_(capacity) {}

  // A sample of the first stream: true, with its partner in `b`, when it completes a pair.
  bool offer_first(const A& a, B& b) { return offer(a, a_side(), b_side(), b); }
  // A sample of the second stream: true, with its partner in `a`, when it completes a pair.
  bool offer_second(const B& b, A& a) { return offer(b, b_side(), a_side(), a); }

  // Samples dropped without a partner, since construction.
  std::uint64_t unpaired() const { return unpaired_; }
  std::size_t waiting_first() const { return n_a_; }
  std::size_t waiting_second() const { return n_b_; }

 private:
  template <class T>
  struct Side {
    std::vector<T>& ring;
    std::size_t& n;
  };
  Side<A> a_side() { return {a_, n_a_}; }
  Side<B> b_side() { return {b_, n_b_}; }

  template <class X, class Y>
  bool offer(const X& x, Side<X> own, Side<Y> other, Y& partner) {
    const std::uint64_t stamp = x.header().stamp_ns();
    for (std::size_t i = 0; i < other.n; ++i)
      if (other.ring[i].header().stamp_ns() == stamp &&
          other.ring[i].header().session_id() == x.header().session_id()) {
        partner = other.ring[i];
        drop_up_to(other, stamp);
        drop_up_to(own, stamp);
        return true;
      }
    if (own.n == own.ring.size()) {  // the oldest never found its partner
      ++unpaired_;
      for (std::size_t i = 1; i < own.n; ++i) own.ring[i - 1] = own.ring[i];
      --own.n;
    }
    own.ring[own.n++] = x;
    return false;
  }
  // Removes the entries up to `stamp`: the one of `stamp` was just paired,
  // the older ones never found their partner.
  template <class T>
  void drop_up_to(Side<T> side, std::uint64_t stamp) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < side.n; ++i) {
      if (side.ring[i].header().stamp_ns() <= stamp) {
        if (side.ring[i].header().stamp_ns() < stamp) ++unpaired_;
        continue;
      }
      if (kept != i) side.ring[kept] = side.ring[i];
      ++kept;
    }
    side.n = kept;
  }

  std::vector<A> a_;
  std::vector<B> b_;
  std::size_t n_a_ = 0, n_b_ = 0;
  std::uint64_t unpaired_ = 0;
};

}  // namespace hyq::runtime
