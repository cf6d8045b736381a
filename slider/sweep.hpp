#pragma once
// mu_D(I_s): the same experiment at several piston drives, in parallel (common/parallel_jobs).
// A point that fails keeps its error message; the others still run.
#include <functional>
#include <string>
#include <vector>

#include "slider_run.hpp"

namespace fl::slider {

struct SweepPoint {
  double I_s = 0;
  RunSummary summary;
  std::string error;  // empty: the run succeeded
};

std::vector<SweepPoint> sweep_I(const RunConfig& base, const std::vector<double>& Is, long jobs,
                                const std::function<void(const std::string&)>& progress = {});

}  // namespace fl::slider
