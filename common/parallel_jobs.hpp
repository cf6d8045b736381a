#pragma once
// Independent runs in parallel (a sweep over I, the samples of procedure S, the slider's sweep):
// job(i) for i in [0, n) on `jobs` threads (0: all cores); every job runs even if another fails,
// then the first failure is rethrown with the job's label (after a SIGINT / SIGTERM: one
// Interrupted naming what each stopped job kept).
#include <cstddef>
#include <functional>
#include <string>

namespace fl {

void parallel_jobs(std::size_t n, long jobs, const std::function<void(std::size_t)>& job,
                   const std::function<std::string(std::size_t)>& label);

}  // namespace fl
