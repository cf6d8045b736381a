#pragma once
// A campaign: a list of runs of procedures O, D and S read from a TOML plan, each run an ordinary
// `granular prepare | shear | static` invocation with its checkpoint, so a campaign stopped at any
// moment (a batch job's wall time, a crash) resumes on the next invocation where every run stopped.
// The plan (docs/campaign.md):
//   [campaign]  out = "DIR"  jobs = 2  threads = 1
//   [[run]]     procedure = "D"  N = 4000  kappa = 3.9e4  zeta = 0.98  seeds = [1, 2]
//               I = [3.2e-5, 3.2e-4]  strain = 4  checkpoint_every = 0.05  series = true
//               options = ["--cell-mass", "0.1"]  tag = "m0.1"   (a variant: "_m0.1" ends its name)
//   [[run]]     procedure = "S"  N = 1372  kappa = 8.4e3  seeds = [1, 2, 3]  fail_strain = 0.5
//   [[run]]     procedure = "O"  N = 4000  kappa = 3.9e4  seeds = [1]
// Every D and S run shears its seed's procedure-O pack, prepared once (DIR/O_<pack>.cfg).
#include <cstddef>
#include <string>
#include <vector>

namespace fl::granular {

struct CampaignRun {
  char procedure = 'D';  // 'O', 'D' or 'S'
  std::size_t N = 0;
  double kappa = 8.4e3, zeta = 0.98;
  unsigned long long seed = 1;
  double I = 0;                  // D
  double strain = 0;             // D: total strain
  double checkpoint_every = 0.05;  // D: strain between checkpoints
  double fail_strain = 0.5;      // S
  bool series = false;           // D: also write the time series (OUT/<run>.series.csv, ~0.25 MB per unit strain)
  std::vector<std::string> options;  // passed on as they are
  std::string tag;               // D, S: appended to the name ("_tag"), so variants of one run (other options) coexist
  std::string pack() const;  // "O_N4000_k3.9e4_s1" (zeta when not 0.98)
  std::string name() const;  // "D_N4000_k3.9e4_s1_I3.2e-05[_tag]", "S_N1372_k8.4e3_s2[_tag]", or pack()
};

struct Campaign {
  std::string out = "campaign";
  long jobs = 1;
  int threads = 1;
  std::vector<CampaignRun> runs;  // expanded over seeds and I, in plan order, each name once
};

// Throws std::invalid_argument naming the file and the bad key (unknown keys are errors too).
Campaign read_campaign(const std::string& path);

// Measured wall time per unit strain (docs/data/cost_table.csv, scripts/cost_table.sh).
struct CostTable {
  struct Row { double I; std::size_t N; double kappa; int threads; double ns_per_particle_step, dt, wall_per_strain; };
  std::vector<Row> rows;
  std::string machine;  // the CPU its header names ("... K cores: CPU, ..."): costs are that machine's
  // Estimated wall seconds of a run: D from the row of the nearest N, kappa and threads, the
  // particle-step cost at the nearest I, scaled to N, with the steps of time step dt (0: the
  // material's default; the campaign passes a run's own --dt as its subcommand parses it); O as
  // ~1.5e6 steps at that cost (the measured procedure-O budget at N = 4000), S as ~1e7 steps (the
  // calibration's typical); NaN without data. (The campaign scales a resumed D run's estimate by the
  // strain it has left.)
  double seconds(const CampaignRun& r, int threads, double dt = 0) const;
};
// Empty when the file is missing, unless `required_by` names who asked for it (an option): then a
// missing file is an error naming it (a typo is not "no estimates").
CostTable read_cost_table(const std::string& path, const char* required_by = nullptr);
// This machine's CPU as the cost table's header names one (/proc/cpuinfo's model name; "" elsewhere).
std::string this_cpu();
// Of several tables (one per machine that measured one), the first whose header names `cpu`, else
// the first with rows (then the estimates are another machine's: the campaign says so); `chosen`
// gets its path ("" when none has rows); `required_by` as read_cost_table's, for each path.
CostTable choose_cost_table(const std::vector<std::string>& paths, const std::string& cpu, std::string& chosen,
                            const char* required_by = nullptr);

// The runs of MPI-style rank `rank` of `size` (runs grouped by pack, groups dealt round-robin, so a
// pack is prepared by one rank only).
std::vector<std::size_t> runs_of_rank(const Campaign& c, int rank, int size);

}  // namespace fl::granular
