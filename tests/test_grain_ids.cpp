// Grain identity and per-contact memory (granular/model/contact_memory.hpp): what a law with history
// (tangential friction) stands on. The memory is exercised with a dummy law: a counter of the
// consecutive steps a pair has been in contact, kept by the engine and checked against a count the
// test keeps itself by grain ids.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <numeric>
#include <random>
#include <utility>

#include "fixture_packs.hpp"
#include "granular/io/configuration.hpp"

using namespace fl::granular;

namespace {
using Key = std::pair<GrainId, GrainId>;

Key key_of(const Engine& e, int i, int j) {
  const GrainId a = e.ids()[std::size_t(i)], b = e.ids()[std::size_t(j)];
  return {std::min(a, b), std::max(a, b)};
}

// One step of the dummy law: every pair in contact counts one more step, a pair that left contact
// restarts at 0 (as a friction spring breaks). `ref` is the test's own count, by ids.
struct ContactCounter {
  std::map<Key, double> ref;
  double longest = 0;
  long checked = 0, ended = 0;

  void after_step(Engine& e) {
    std::map<GrainId, int> index;  // id -> index now (the engine may have sorted)
    for (std::size_t k = 0; k < e.size(); ++k) index[e.ids()[k]] = int(k);
    std::map<Key, double> now;
    for (const auto& c : e.contacts()) now[key_of(e, c.i, c.j)] = 0;
    for (const auto& [k, n] : ref)  // pairs that left contact: their listed slots restart at 0
      if (!now.count(k)) {
        ++ended;
        if (double* v = e.contact_memory(index.at(k.first), index.at(k.second))) *v = 0;
      }
    for (auto& [k, n] : now) {
      const auto old = ref.find(k);
      n = (old == ref.end() ? 0 : old->second) + 1;
      double* v = e.contact_memory(index.at(k.first), index.at(k.second));
      REQUIRE(v != nullptr);  // a pair in contact is always listed
      *v += 1;
      longest = std::max(longest, n);
    }
    ref.swap(now);
  }
  // The engine's values against the test's count, pair by pair.
  void check(Engine& e) {
    std::map<GrainId, int> index;
    for (std::size_t k = 0; k < e.size(); ++k) index[e.ids()[k]] = int(k);
    long bad = 0;
    for (const auto& [k, n] : ref) {
      const double* v = e.contact_memory(index.at(k.first), index.at(k.second));
      if (v == nullptr || *v != n) ++bad;
      ++checked;
    }
    CHECK(bad == 0);
  }
};

Configuration sheared_pack() {
  Configuration c = testing::fixture_pack(256, 3);
  c.control.stress_axis[0] = c.control.stress_axis[2] = false;
  c.control.stress_axis[1] = true;
  c.control.stress_shear = false;
  c.control.shear_rate = 0.2;  // pairs enter and leave the list and contacts open within the test's steps
  c.gdot = c.control.shear_rate;  // the state's rate (a state with dynamics continues with its own)
  return c;
}

EngineOptions sorting_often() {
  EngineOptions eo = testing::options();
  eo.dt = default_dt(HertzContact{});
  eo.sort_interval = 50;  // a sort (grains permuted, list rebuilt) every 50 steps
  return eo;
}

std::map<GrainId, Vec3> real_by_id(const Engine& e) {
  std::map<GrainId, Vec3> out;
  for (std::size_t k = 0; k < e.size(); ++k) {
    const Vec3 s = e.scaled()[k];
    out[e.ids()[k]] = e.cell().to_real({wrap01(s.x), wrap01(s.y), wrap01(s.z)});
  }
  return out;
}
}  // namespace

TEST_CASE("a grain keeps its id through the spatial sorts: a sort permutes the indices, not the grains") {
  Configuration c = sheared_pack();
  // the grains in a random order, ids 0 .. N-1 in that order: the next sort permutes them all
  std::vector<std::size_t> p(c.s.size());
  std::iota(p.begin(), p.end(), 0);
  std::shuffle(p.begin(), p.end(), std::mt19937(7));
  Configuration q = c;
  for (std::size_t k = 0; k < p.size(); ++k) { q.s[k] = c.s[p[k]]; q.u[k] = c.u[p[k]]; q.f[k] = c.f[p[k]]; q.a[k] = c.a[p[k]]; }
  q.id.clear();
  Engine e(Model{q.contact, sorting_often()}, q);
  REQUIRE(e.ids() == sequential_ids(e.size()));
  if (const long to_sort = (50 - e.steps() % 50) % 50; to_sort > 0) e.run(to_sort);  // the next step sorts first
  REQUIRE(e.ids() == sequential_ids(e.size()));
  const auto before = real_by_id(e);
  const auto ids_before = e.ids();
  e.step();
  CHECK(e.ids() != ids_before);  // the sort moved grains in memory ...
  double worst = 0;              // ... and each id's position moved by one step's displacement only
  for (const auto& [id, r] : real_by_id(e)) {
    Vec3 d = r - before.at(id);
    d.x -= e.cell().L1 * std::nearbyint(d.x / e.cell().L1);  // periodic images (a wrap)
    d.y -= e.cell().L2 * std::nearbyint(d.y / e.cell().L2);
    d.z -= e.cell().L3 * std::nearbyint(d.z / e.cell().L3);
    worst = std::max(worst, std::sqrt(norm2(d)));
  }
  CHECK(worst < 1e-2);
  CHECK_NOTHROW(check_ids(e.ids(), e.size()));
}

TEST_CASE("per-contact memory survives list rebuilds and sorts: a counter kept by the engine equals the test's count by ids, on one thread and in a team") {
  EngineOptions eo = sorting_often();
  eo.threads = GENERATE(1, 2);  // 2: run() lists in parts and remaps on thread 0
  INFO("threads " << eo.threads);
  Engine e(Model{HertzContact{}, eo}, sheared_pack());
  e.keep_contact_memory(1);
  ContactCounter count;
  const long builds0 = e.neighbor_builds();
  for (int k = 0; k < 1000; ++k) {
    e.run(1);
    count.after_step(e);
    if (k % 10 == 9) count.check(e);
  }
  INFO("list builds " << e.neighbor_builds() - builds0 << ", longest contact " << count.longest << " steps, "
                       << count.ended << " contacts ended");
  CHECK(e.neighbor_builds() - builds0 >= 20 + 5);  // 20 sorts and the rebuilds the motion asked for
  CHECK(count.longest > 500);                      // contacts that outlived many builds
  CHECK(count.ended > 100);                        // and contacts that opened (their slots restarted)
  CHECK(count.checked > 50000);
}

TEST_CASE("per-contact memory and ids survive a restart file: the continued run counts as the uninterrupted one") {
  const EngineOptions eo = sorting_often();
  Engine A(Model{HertzContact{}, eo}, sheared_pack());
  A.keep_contact_memory(1);
  ContactCounter ca;
  for (int k = 0; k < 330; ++k) { A.step(); ca.after_step(A); }
  const std::string path = (std::filesystem::temp_directory_path() / "fl_memory_restart.cfg").string();
  write_configuration(path, snapshot(A, 3));
  const Configuration r = read_configuration(path);
  std::filesystem::remove(path);
  REQUIRE(r.memory.width == 1);
  CHECK(r.memory.pairs() == ca.ref.size());  // the pairs in contact (zero ones need no line)
  CHECK(r.id == A.ids());
  Engine B(Model{r.contact, eo}, r);
  ContactCounter cb;
  cb.ref = ca.ref;
  cb.check(B);  // the memory came back with the file, on B's fresh list
  for (int k = 0; k < 300; ++k) {
    A.step(); ca.after_step(A);
    B.step(); cb.after_step(B);
  }
  CHECK(A.ids() == B.ids());
  CHECK(A.scaled() == B.scaled());  // the restart is exact (the memory does not enter the force: a dummy law)
  cb.check(B);
  CHECK(ca.ref == cb.ref);
}

TEST_CASE("grain ids round-trip through LAMMPS data files (atom id = grain id + 1) and .cfg files of format v1 read as 0 .. N-1") {
  Engine e(Model{HertzContact{}, sorting_often()}, sheared_pack());
  e.run(120);  // two sorts: ids no longer in index order
  const Configuration c = snapshot(e, 3);
  REQUIRE(c.id != sequential_ids(c.s.size()));
  const auto dir = std::filesystem::temp_directory_path();
  const std::string data = (dir / "fl_ids.data").string(), cfg = (dir / "fl_ids.cfg").string();
  write_lammps_data(data, c);
  const Configuration l = read_lammps_data(data);
  write_configuration(cfg, c);
  const Configuration k = read_configuration(cfg);
  CHECK(k.id == c.id);
  REQUIRE(l.id.size() == c.id.size());
  std::map<GrainId, Vec3> mine;
  for (std::size_t i = 0; i < c.s.size(); ++i) mine[c.id[i]] = c.cell.to_real({wrap01(c.s[i].x), wrap01(c.s[i].y), wrap01(c.s[i].z)});
  double worst = 0;
  for (std::size_t i = 0; i < l.s.size(); ++i) worst = std::max(worst, std::sqrt(norm2(l.cell.to_real(l.s[i]) - mine.at(l.id[i]))));
  CHECK(worst < 1e-12);
  // the same file in format v1: no id column, the grains are 0 .. N-1 in file order
  std::ifstream in(cfg);
  std::string text((std::istreambuf_iterator<char>(in)), {}), v1;
  std::istringstream lines(text);
  bool grains = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# frictionless granular configuration v2", 0) == 0) line[39] = '1';
    else if (grains && line != "end") line = line.substr(line.find(' ') + 1);
    if (line.rfind("grains", 0) == 0) grains = true;
    v1 += line + "\n";
  }
  std::ofstream(cfg) << v1;
  const Configuration o = read_configuration(cfg);
  CHECK(o.id.empty());
  CHECK(o.s == c.s);
  std::ofstream(cfg) << "# frictionless granular configuration v3\nN 2\nend\n";
  CHECK_THROWS_WITH(read_configuration(cfg), Catch::Contains("v3") && Catch::Contains("v1 to v2"));
  std::filesystem::remove(cfg);
  std::filesystem::remove(data);
}

TEST_CASE("a frictionless run keeps no per-contact memory: its files have no contacts section") {
  const Configuration& p = testing::fixture_pack(256, 3);
  auto e = testing::engine_of(p);
  CHECK(e->contact_memory_width() == 0);
  CHECK(e->contact_memory(0, 1) == nullptr);
  const std::string path = (std::filesystem::temp_directory_path() / "fl_nomemory.cfg").string();
  write_configuration(path, snapshot(*e, 3));
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  CHECK(text.find("\ncontacts ") == std::string::npos);
  std::filesystem::remove(path);
}
