// granular analyze: contacts, z, rattlers, Phi, stress (and bond order) of a configuration.
#include <cmath>
#include <iostream>
#include <memory>

#include "granular/observe/analysis.hpp"
#include "report.hpp"
#include "subcommand.hpp"

namespace fl::granular::cli {

namespace {
struct AnalyzeArgs {
  std::string file, contacts, grains;
  MaterialFlags material;
  double gdot = 0;
  bool bond = false, json_out = false;
};

int run_analyze(const AnalyzeArgs& a) {
  if (!a.grains.empty()) check_writable(a.grains, "--grains");
  if (!a.contacts.empty()) check_writable(a.contacts, "--contacts");
  check_distinct_files({{a.grains, "--grains"}, {a.contacts, "--contacts"}}, {{a.file, "the configuration"}});
  Configuration c = load_configuration(a.file, a.material.contact(), a.gdot);
  a.material.refuse_for(c, a.file, {"--gdot"});
  if (!c.has_material) c.control.shear_rate = a.gdot;  // ours continue with their own rates
  const auto e = continue_engine(c, 0, 1, engine_backend());
  // forces and residuals from the positions, not as the file stores them (an edited or foreign file's
  // stored forces need not belong to its positions; for our own they are the same bits)
  e->refresh_forces();
  const auto cs = e->contacts();
  const PackingStats st = analyze(*e, cs);
  const BondOrder bo = a.bond ? bond_order(*e) : BondOrder{};
  auto wrapped = [&](std::size_t i) {
    const Vec3& s = e->scaled()[i];
    return e->cell().to_real({wrap01(s.x), wrap01(s.y), wrap01(s.z)});
  };
  OutputWrites writes;  // each output where it can be, the JSON below in any case, then the failures
  if (!a.contacts.empty()) writes.attempt([&] {
    CsvWriter w(a.contacts, {{"id_i", "1"}, {"id_j", "1"}, {"x1_i", "a"}, {"x2_i", "a"}, {"x3_i", "a"}, {"x1_j", "a"},
                             {"x2_j", "a"}, {"x3_j", "a"}, {"force", "P a^2"}, {"overlap", "a"}});
    for (const auto& k : cs) {
      const Vec3 ri = wrapped(k.i);
      // the partner as seen from i (minimum image), so that the segment has the contact's length
      const Vec3 rj = ri + (1 - k.overlap) * k.n;
      w.row({double(e->ids()[k.i]), double(e->ids()[k.j]), ri.x, ri.y, ri.z, rj.x, rj.y, rj.z, k.force, k.overlap});
    }
    w.close();
  });
  if (!a.grains.empty()) writes.attempt([&] {
    std::vector<int> deg(e->size(), 0);
    for (const auto& k : cs)
      if (k.force > 0) { ++deg[k.i]; ++deg[k.j]; }
    std::vector<Column> cols{{"id", "1"}, {"x1", "a"}, {"x2", "a"}, {"x3", "a"}, {"contacts", "1"}, {"rattler", "0/1"}};
    if (a.bond) { cols.push_back({"Q4", "1"}); cols.push_back({"Q6", "1"}); }
    CsvWriter w(a.grains, cols);
    for (std::size_t i = 0; i < e->size(); ++i) {
      const Vec3 r = wrapped(i);
      std::vector<double> row{double(e->ids()[i]), r.x, r.y, r.z, double(deg[i]), double(st.is_rattler[i])};
      if (a.bond) { row.push_back(bo.Q4[i]); row.push_back(bo.Q6[i]); }
      w.row(row);
    }
    w.close();
  });
  json j{{"file", a.file}, {"format", c.has_material ? "frictionless" : "lammps"}, {"N", st.N},
         {"kappa", e->contact().kappa}, {"zeta", e->contact().zeta}, {"phi", st.phi}, {"contacts", st.contacts},
         {"z", st.z}, {"z_backbone", st.z_backbone}, {"rattler_fraction", st.rattler_fraction},
         {"sigma", mat_json(st.sigma)}, {"sigma_contact", mat_json(st.sigma_contact)}, {"pressure", st.pressure},
         {"mu", std::abs(st.sigma(0, 1)) / st.sigma(1, 1)}, {"max_force_residual", st.max_force_residual},
         {"kinetic_energy_per_grain", st.kinetic_energy_per_grain}, {"gamma", e->cell().gamma()}};
  if (a.bond) j.update(bond_order_summary(bo));
  if (a.json_out) std::cout << json_text(j);
  else std::cout << j.dump(2) << "\n";
  writes.raise();  // an output that failed: named, exit non-zero (the result is on stdout)
  return 0;
}
}  // namespace

Subcommand analyze_command() {
  return {"analyze", "contacts, z, rattlers, phi and stress of a configuration (ours or LAMMPS)",
          [](CLI::App& app) -> Action {
            auto a = std::make_shared<AnalyzeArgs>();
            app.add_option("file", a->file, "configuration (.cfg) or LAMMPS data file")->required();
            add_material_flags(app, a->material);
            app.add_option("--gdot", a->gdot, "LAMMPS files: shear rate of the streaming velocity to subtract")
                ->capture_default_str();
            app.add_flag("--json", a->json_out, "print JSON");
            app.add_flag("--bond-order", a->bond,
                         "local Q4, Q6 and fcc/hcp-like fractions (Appendix); 'ordered' if they exceed 30 %");
            app.add_option("--contacts", a->contacts, "write the contact list (CSV: the two grain ids, positions, force, overlap) to this file");
            app.add_option("--grains", a->grains,
                           "write the grains (CSV: id, x1, x2, x3, contacts, rattler; Q4, Q6 with --bond-order) to this file");
            return [a] { return run_analyze(*a); };
          }};
}

}  // namespace fl::granular::cli
