#pragma once
// JSON and text at the edge: the reports of the typed library results.
#include "common/io.hpp"
#include "granular/ensemble.hpp"
#include "granular/state.hpp"

namespace fl::granular::cli {

json mat_json(const Mat3& m);
json to_json(const SizeRow& r);
json to_json(const Eq13Fit& f);
json to_json(const SweepFits& f);

}  // namespace fl::granular::cli
