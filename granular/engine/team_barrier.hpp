#pragma once
// The barrier of the engine's thread team (Engine::run with threads > 1): a thread that arrives
// early spins briefly (a balanced step's threads meet within microseconds), then sleeps on the
// futex instead of spinning on: with another CPU-bound process on the machine a spinning waiter
// holds the core its partner needs (OpenMP's active barriers: 30-160x slower than one thread;
// when the cores are shared the team runs solo instead: team_schedule.hpp).
#include <atomic>
#include <chrono>
#include <climits>
#if defined(__linux__)
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#else
#include <thread>
#endif

namespace fl::granular {

class TeamBarrier {
public:
  explicit TeamBarrier(int threads, double spin_us = 20) : n_(threads), spin_(std::chrono::duration<double, std::micro>(spin_us)) {}

  void wait() {
    const unsigned gen = gen_.load(std::memory_order_acquire);
    if (count_.fetch_add(1, std::memory_order_acq_rel) == n_ - 1) {
      count_.store(0, std::memory_order_relaxed);
      gen_.store(gen + 1, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) wake();
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0;; ++k) {
      if (gen_.load(std::memory_order_acquire) != gen) return;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
      if ((k & 15) == 15 && std::chrono::steady_clock::now() - t0 > spin_) break;
    }
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    while (gen_.load(std::memory_order_seq_cst) == gen) sleep_while(gen);
    sleepers_.fetch_sub(1, std::memory_order_seq_cst);
  }

private:
  // futex on the generation word: sleeps only while it still equals gen (no lost wake-up)
  void sleep_while(unsigned gen) {
#if defined(__linux__)
    syscall(SYS_futex, reinterpret_cast<unsigned*>(&gen_), FUTEX_WAIT_PRIVATE, gen, nullptr, nullptr, 0);
#else
    (void)gen;
    std::this_thread::yield();
#endif
  }
  void wake() {
#if defined(__linux__)
    syscall(SYS_futex, reinterpret_cast<unsigned*>(&gen_), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
#endif
  }
  alignas(64) std::atomic<int> count_{0};
  alignas(64) std::atomic<int> sleepers_{0};
  alignas(64) std::atomic<unsigned> gen_{0};
  int n_;
  std::chrono::duration<double, std::micro> spin_;
};

}  // namespace fl::granular
