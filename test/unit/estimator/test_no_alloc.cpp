// Estimator::step does not allocate: a counting global operator new (and
// malloc interposition, which also catches Eigen's own allocations) in this
// binary, around the first (initialising) step, regular steps, a swing, a
// rejected sample and a reset.
#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "estimator_test_util.hpp"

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

using namespace esttest;

struct AllocationCount {
  long news0 = g_news.load(), mallocs0 = g_mallocs.load();
  long news() const { return g_news.load() - news0; }
  long mallocs() const { return g_mallocs.load() - mallocs0; }
};

TEST(NoAllocation, CountersWork) {
  AllocationCount c;
  auto* p = new std::vector<int>(100);
  Eigen::VectorXd x(1000);
  x.setZero();
  delete p;
  EXPECT_GE(c.news(), 1);
  EXPECT_GE(c.mallocs(), 3);
}

TEST(NoAllocation, Step) {
  for (bool imu : {true, false}) {
    synth::Config cfg;
    cfg.noise = synth::Noise::realistic();
    cfg.imu_has_orientation = imu;
    cfg.swings[0].push_back({0.3, 0.6, Eigen::Vector3d(0.02, 0, 0), 0.05});
    cfg.swings[3].push_back({0.3, 0.6, Eigen::Vector3d(0.02, 0, 0), 0.05});
    synth::SyntheticRobot robot(hyqModel(), cfg);
    const std::vector<synth::Sample> samples = robot.generate(1000);
    he::EstimatorInput bad = samples[500].input;
    bad.gyro.x() = std::numeric_limits<double>::quiet_NaN();
    he::Estimator est(hyqModel(), he::EstimatorParams{});
    double sink = 0.0;

    AllocationCount c;
    for (size_t k = 0; k < samples.size(); ++k) {
      if (k == 500) sink += est.step(bad) == he::StepVerdict::Rejected ? 1.0 : 0.0;
      if (k == 800) est.reset();
      sink += est.step(samples[k].input) == he::StepVerdict::Ok ? 1.0 : 0.0;
      sink += est.output().com_position.x();
    }
    const long news = c.news(), mallocs = c.mallocs();
    EXPECT_EQ(news, 0) << "imu orientation " << imu;
    EXPECT_EQ(mallocs, 0) << "imu orientation " << imu;
    EXPECT_TRUE(std::isfinite(sink));
  }
}

}  // namespace
