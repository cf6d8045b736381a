// One-way latency of a cache line between cores 0 and 1 (ping-pong on one atomic), for
// docs/performance.md: the price of every grain row or force a thread team shares per step.
// Built and run by scripts/bench_granular.sh (not part of the project's build).
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

static void pin(int cpu) {
  cpu_set_t c;
  CPU_ZERO(&c);
  CPU_SET(cpu, &c);
  pthread_setaffinity_np(pthread_self(), sizeof c, &c);
}

int main() {
  alignas(64) static std::atomic<int> a{0};
  const int n = 200000;
  std::thread partner([&] {
    pin(1);
    for (int i = 0; i < n; ++i) {
      while (a.load(std::memory_order_acquire) != 2 * i + 1) {}
      a.store(2 * i + 2, std::memory_order_release);
    }
  });
  pin(0);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    a.store(2 * i + 1, std::memory_order_release);
    while (a.load(std::memory_order_acquire) != 2 * i + 2) {}
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  partner.join();
  std::printf("%.0f\n", ns / n / 2);
}
