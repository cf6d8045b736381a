#include "sweep.hpp"

#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "common/parallel_jobs.hpp"

namespace fl::slider {

std::vector<SweepPoint> sweep_I(const RunConfig& base, const std::vector<double>& Is, long jobs,
                                const std::function<void(const std::string&)>& progress) {
  if (base.params.drive != Drive::Piston) throw std::invalid_argument("--sweep-I needs --drive piston");
  std::vector<SweepPoint> out(Is.size());
  std::mutex mtx;
  parallel_jobs(
      Is.size(), jobs,
      [&](std::size_t i) {
        RunConfig ci = base;
        ci.I_s = Is[i];
        ci.params.V = 0;
        ci.timeseries.clear();
        out[i].I_s = Is[i];
        try { out[i].summary = run_experiment(ci); } catch (const std::exception& e) { out[i].error = e.what(); }
        if (progress) {
          char b[96];
          std::snprintf(b, sizeof b, "[sweep] I_s = %.4g done (%zu/%zu)", Is[i], i + 1, Is.size());
          std::lock_guard<std::mutex> lk(mtx);
          progress(b);
        }
      },
      [&](std::size_t i) { return "I_s = " + std::to_string(Is[i]); });
  return out;
}

}  // namespace fl::slider
