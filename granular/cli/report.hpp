#pragma once
// JSON and text at the edge: the reports of the typed library results.
#include <string>

#include "common/io.hpp"
#include "granular/ensemble.hpp"
#include "granular/procedure_d.hpp"
#include "granular/procedure_s.hpp"
#include "granular/state.hpp"

namespace fl::granular::cli {

json mat_json(const Mat3& m);
json to_json(const SizeRow& r);
json to_json(const Eq13Fit& f);
json to_json(const SweepFits& f);

// procedure D: the summary (the keys of docs/granular.md), the time series and the profile series
json to_json(const ShearResult& r);
void write_shear_series(const std::string& path, const ShearResult& r);
void write_profile_series(const std::string& path, const ShearResult& r);
std::string progress_line(const ShearProgress& p);

// procedure S
json to_json(const StaticResult& r);
std::string progress_line(const StaticProgress& p);

}  // namespace fl::granular::cli
