// Balancer::step does not allocate: a counting global operator new and malloc
// interposition (glibc) in this binary.
#include <malloc.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

#include "test_util.hpp"

namespace {
std::atomic<long> g_news{0};
std::atomic<long> g_mallocs{0};
}  // namespace

void* operator new(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t al) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) { return operator new(n, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(a, n);
  return *out ? 0 : ENOMEM;
}
}

namespace {
struct AllocationCount {
  long news0 = g_news.load(), mallocs0 = g_mallocs.load();
  long news() const { return g_news.load() - news0; }
  long mallocs() const { return g_mallocs.load() - mallocs0; }
};
}  // namespace

TEST(NoAllocation, CountersWork) {
  AllocationCount c;
  auto* p = new std::vector<int>(100);
  Eigen::VectorXd x(1000);
  x.setZero();
  delete p;
  EXPECT_GE(c.news(), 1);
  EXPECT_GE(c.mallocs(), 2);
}

TEST(NoAllocation, BalancerStep) {
  const hm::Model& m = btest::hyqModel();
  hb::BalancerParams params;
  hb::Balancer bal(m, params);
  hb::BalancerParams paper = params;
  paper.feedforward = hb::Feedforward::Paper;
  hb::Balancer bal_paper(m, paper);
  std::mt19937 rng(41);
  std::vector<hb::BalancerInput> inputs;
  for (int n = 0; n < 6; ++n) {
    const hb::StancePair pair = n % 2 ? hb::StancePair::RF_LH : hb::StancePair::LF_RH;
    const hm::ConfigVector q = btest::randomStance(rng, pair);
    hm::TangentVector v;
    for (int i = 0; i < hm::kNv; ++i) v[i] = btest::uniform(rng, -0.3, 0.3);
    hb::BalancerInput in = btest::inputFrom(q, v, pair);
    in.y_m_ref = hb::virtualCoordinates(btest::lineOf(q, pair), pair, q).tail<hb::kNumMotion>();
    in.y_h_reference.count = hb::kMaxPreviewSamples;
    for (int k = 0; k < in.y_h_reference.count; ++k) in.y_h_reference.y_d[k] = 0.001 * k;
    inputs.push_back(in);
  }
  hb::BalancerInput bad = inputs[0];
  bad.qd[2] = std::nan("");
  inputs.push_back(bad);
  hb::BalancerInput unreachable = inputs[1];
  unreachable.y_m_ref[hb::kMl] = 3.0;
  inputs.push_back(unreachable);
  hb::BalancerOutput out;
  double sink = 0.0;
  int ok = 0;

  AllocationCount c;
  for (const hb::BalancerInput& in : inputs) {
    ok += bal.step(in, out) == hb::BalancerVerdict::Ok;
    sink += out.tau_ff.sum() + out.L;
    ok += bal_paper.step(in, out) == hb::BalancerVerdict::Ok;
    sink += out.tau_ff.sum();
  }
  const long news = c.news(), mallocs = c.mallocs();

  EXPECT_EQ(news, 0);
  EXPECT_EQ(mallocs, 0);
  EXPECT_EQ(ok, 12);
  EXPECT_TRUE(std::isfinite(sink));
}
