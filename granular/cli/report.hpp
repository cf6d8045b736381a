#pragma once
// JSON and text at the edge: the reports of the typed library results.
#include <string>

#include "common/io.hpp"
#include "granular/observe/ensemble.hpp"
#include "granular/protocols/procedure_d.hpp"
#include "granular/protocols/procedure_s.hpp"
#include "granular/engine/state.hpp"

namespace fl::granular::cli {

json mat_json(const Mat3& m);
// the material keys of every summary: kappa, zeta, damping_convention
void put_material(json& j, const HertzContact& c);
// the cell law's keys: cell_law, its parameters (cell_mass, cell_damping or relax_time), max_rate
void put_cell_law(json& j, CellLaw law, double mass, double damping, double relax_time, double max_rate);
json to_json(const SizeRow& r);
json to_json(const Eq14Fit& f);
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
