#pragma once
// The slider's reports at the edge: one JSON object (keys in docs/slider.md), the human summary,
// and the sweep table (text, CSV, JSON).
#include <string>
#include <vector>

#include "common/io.hpp"
#include "sweep.hpp"

namespace fl::slider {

json to_json(const RunSummary& s);
void print_human(const RunSummary& s);
// Prints (text or one JSON object) and writes the CSV (if csv_path); returns the number of failed points.
int report_sweep(const std::vector<SweepPoint>& points, bool json_out, const std::string& csv_path);

}  // namespace fl::slider
