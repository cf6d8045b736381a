#include "parallel_jobs.hpp"

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "interrupt.hpp"

namespace fl {

void parallel_jobs(std::size_t n, long jobs, const std::function<void(std::size_t)>& job,
                   const std::function<std::string(std::size_t)>& label) {
  if (jobs < 0) throw std::invalid_argument("--jobs must be >= 0 (0: all cores)");
  const unsigned nt = jobs > 0 ? unsigned(jobs) : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::string> errs(n);
  std::vector<char> stopped(n, 0);  // the job ended on SIGINT / SIGTERM (it saved what it could)
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n;) {
      try {
        job(i);
      } catch (const Interrupted& ex) {
        errs[i] = ex.what();
        stopped[i] = 1;
      } catch (const std::exception& ex) {
        errs[i] = ex.what();
      }
    }
  };
  const std::size_t nw = std::min<std::size_t>(nt, n);
  if (nw <= 1) worker();  // no thread for a single job
  else {
    std::vector<std::thread> pool;
    for (std::size_t w = 0; w < nw; ++w) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  }
  if (const int sig = interrupt_signal()) {
    std::string what;
    for (std::size_t i = 0; i < n; ++i)
      if (stopped[i]) what += (what.empty() ? "" : "; ") + label(i) + ": " + errs[i];
    if (!what.empty()) throw Interrupted(sig, what);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!errs[i].empty()) throw std::runtime_error(label(i) + ": " + errs[i]);
}

}  // namespace fl
