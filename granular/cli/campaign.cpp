// granular campaign: the runs of a TOML plan (granular/workflow/campaign.hpp, docs/campaign.md), each an
// ordinary `granular prepare | shear | static` child process with its checkpoint, --jobs at a
// time; started again, it skips finished runs and resumes the others from their checkpoints. Under
// `mpirun -np K` (Open MPI's OMPI_COMM_WORLD_RANK / _SIZE, or PMI_RANK / PMI_SIZE) each rank takes
// its share of the packs and their runs; ranks share nothing but the output folder. A task holds an
// exclusive lock (flock) on its log while it runs, shared with its child, so two campaigns started on
// one plan (two batch jobs, a job and a resubmission) never run one task twice: the second skips it,
// waits for a pack the first is making, and takes a run over if the first stops.
#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "common/interrupt.hpp"
#include "common/io.hpp"
#include "granular/workflow/campaign.hpp"
#include "granular/protocols/procedure_d.hpp"
#include "subcommand.hpp"

extern char** environ;

namespace fl::granular::cli {

namespace {
namespace fs = std::filesystem;

struct CampaignArgs {
  std::string plan;
  std::vector<std::string> cost_tables;  // empty: docs/data/cost_table.csv and docs/data/cost_table_*.csv
  long jobs = 0;
  double stop_after = 0;
  bool dry_run = false, summary_only = false;
};

// docs/data/cost_table.csv, then the other machines' docs/data/cost_table_*.csv in name order
std::vector<std::string> default_cost_tables() {
  std::vector<std::string> out{"docs/data/cost_table.csv"}, more;
  std::error_code ec;
  for (fs::directory_iterator it("docs/data", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("cost_table_", 0) == 0 && it->path().extension() == ".csv") more.push_back(it->path().string());
  }
  std::sort(more.begin(), more.end());
  out.insert(out.end(), more.begin(), more.end());
  return out;
}

bool nonempty(const std::string& p) {
  std::error_code ec;
  return fs::exists(p, ec) && fs::file_size(p, ec) > 0;
}

std::string self_exe() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this program's path (/proc/self/exe): " + ec.message());
  return p.string();
}

// A run counts as done only when its result is whole: a JSON object (a file cut short by a full disk
// or a killed writer does not parse, and is run again rather than counted for ever).
bool finished_result(const std::string& p) {
  if (!nonempty(p)) return false;
  try {
    std::ifstream in(p);
    const json d = json::parse(in);
    return d.is_object() && d.contains("provenance");
  } catch (const std::exception&) {
    return false;
  }
}

// This process's MPI rank and size, from the launcher's variables (Open MPI's, else PMI's). Both of
// one family or neither: a stray PMI_SIZE left in a shell would otherwise make a lone campaign run
// one rank's share of the plan and exit 0.
std::pair<int, int> mpi_rank_size() {
  auto var = [](const char* k) -> std::optional<int> {
    const char* v = std::getenv(k);
    if (!v) return std::nullopt;
    char* end = nullptr;
    const long x = std::strtol(v, &end, 10);
    if (end == v || *end != 0 || x < 0 || x > 1000000)
      throw std::invalid_argument(std::string(k) + "='" + v + "' is not an MPI rank or size");
    return static_cast<int>(x);
  };
  for (const auto& [rk, sk] : {std::pair{"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"}, std::pair{"PMI_RANK", "PMI_SIZE"}}) {
    const auto r = var(rk), s = var(sk);
    if (!r && !s) continue;
    if (!r || !s)
      throw std::invalid_argument(std::string(r ? rk : sk) + " is set but " + (r ? sk : rk) +
                                  " is not: not an MPI launch (unset it to run the whole plan here)");
    if (*s < 1 || *r >= *s)
      throw std::invalid_argument("bad MPI rank " + std::to_string(*r) + " of " + std::to_string(*s) + " (" + rk + ", " + sk + ")");
    return {*r, *s};
  }
  return {0, 1};
}

std::string clock_in(double seconds) {
  const std::time_t t = std::time(nullptr) + static_cast<std::time_t>(seconds);
  char b[32];
  std::strftime(b, sizeof b, "%H:%M UTC", std::gmtime(&t));
  return b;
}

std::string duration(double s) {
  char b[32];
  if (!std::isfinite(s)) return "?";
  if (s < 120) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.0f min", s / 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

// One child: argv, stdout to `out` (a .tmp, renamed on success), stderr appended to `log`.
struct Task {
  std::string name;             // run or pack name
  std::vector<std::string> argv;         // fresh start
  std::vector<std::string> argv_resume;  // when `checkpoint` exists at the start (another campaign may have made it)
  std::string checkpoint;
  std::string out, log, json;   // json: the finished result (out renamed)
  std::vector<std::string> remove_on_success;
  double estimate = NAN;
  pid_t pid = 0;
  int lock = -1;                // the log, open and flock'ed while the task runs
  std::chrono::steady_clock::time_point t0;
  int pack_task = -1;           // the task that prepares its pack (-1: the pack was there already)
  bool done = false, failed = false, elsewhere = false;  // elsewhere: another campaign holds its lock
  // fresh start, or resumed from the checkpoint if it exists when the task starts (another campaign may have made it)
  const std::vector<std::string>& command() const { return !checkpoint.empty() && nonempty(checkpoint) ? argv_resume : argv; }
};

// A child's options as its own subcommand parses them (the registry's parser and its checks of the
// parsed options, nothing run): an option it does not take, or one the run would not use, fails
// now, naming the run, not when the run starts hours later. Returns the child's --dt (0: the
// material's default), which prices the estimate.
double parse_child(const std::string& name, const std::vector<std::string>& argv) {
  for (const auto& sc : registry()) {
    if (sc.name != argv.at(1)) continue;
    CLI::App app{sc.help, sc.name};
    const Action keep = sc.setup(app);  // never run, but it owns the variables the options write: parsing only
    std::vector<std::string> args(argv.rbegin(), argv.rend() - 2);  // CLI11 takes them reversed, without program and subcommand
    try {
      app.parse(args);
    } catch (const CLI::ParseError& e) {
      throw std::invalid_argument("run " + name + ": `granular " + sc.name + "` refuses its plan options: " + e.what());
    }
    if (sc.name == "shear" || sc.name == "static") {
      // D and S run on the campaign's own packs, which carry their material: the options a run
      // would refuse when it starts (MaterialFlags::refuse_for) are refused here, before anything runs
      std::vector<std::string> material = MaterialFlags::names();
      material.push_back("--gdot");  // shear's other option for LAMMPS files (shear.cpp's refuse_for)
      std::string given;
      for (const std::string& o : material)
        if (const CLI::Option* opt = app.get_option_no_throw(o); opt && opt->count()) given += (given.empty() ? "" : ", ") + o;
      if (!given.empty())
        throw std::invalid_argument("run " + name + ": options " + given + " apply to LAMMPS data files only; the run's pack "
                                    "carries its material (set kappa and zeta in the plan's [[run]]; shear --set-zeta changes the damping)");
    }
    const CLI::Option* dt = app.get_option_no_throw("--dt");
    return dt && dt->count() ? dt->as<double>() : 0.0;
  }
  throw std::logic_error("campaign: no subcommand " + argv.at(1));
}

// The task's lock: its log opened and flock'ed (exclusive, not blocking); false when another
// campaign holds it. The child gets the same open file as its stderr, so the lock lasts as long as
// the child even if this campaign dies.
bool take_lock(Task& t) {
  if (t.lock >= 0) return true;
  const int fd = open(t.log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open the log " + t.log + ": " + std::strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    close(fd);
    if (e == EWOULDBLOCK) return false;
    throw std::runtime_error("cannot lock the log " + t.log + ": " + std::strerror(e));
  }
  t.lock = fd;
  return true;
}

void release_lock(Task& t) {
  if (t.lock >= 0) close(t.lock);
  t.lock = -1;
}

pid_t spawn(const Task& t) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, t.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, t.lock, 2);  // the locked log: the child holds the lock too
  const auto& argv = t.command();
  std::vector<char*> av;
  for (const auto& s : argv) av.push_back(const_cast<char*>(s.c_str()));
  av.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, av[0], &fa, nullptr, av.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + t.argv[0] + " for " + t.name + ": " + std::strerror(rc));
  return pid;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// DIR/summary.csv: one row per run of the plan, with its status and the main results.
void write_summary(const Campaign& c, const std::string& path) {
  std::string text = "name,procedure,N,kappa,zeta,seed,tag,I,strain,status,mu,mu_err,phi,phi_err,mu_stat,wall_s\n";
  for (const auto& r : c.runs) {
    const std::string j = c.out + "/" + r.name() + ".json";
    std::string status = "pending", mu, mue, phi, phie, mus, wall;
    if (nonempty(j)) {  // a whole result is done; a cut one is unreadable (and run again)
      try {
        std::ifstream in(j);
        const json d = json::parse(in);
        status = "done";
        auto get = [&](const char* k) { return d.contains(k) && d[k].is_number() ? fmt(d[k].get<double>()) : std::string(); };
        mu = get("mu"); mue = get("mu_err"); phi = get("phi"); phie = get("phi_err"); mus = get("mu_stat"); wall = get("wall_s");
      } catch (const std::exception&) {
        status = "unreadable";
      }
    } else if (nonempty(c.out + "/ck_" + r.name() + ".cfg")) {
      status = "checkpointed";
    }
    text += r.name() + "," + r.procedure + "," + std::to_string(r.N) + "," + fmt(r.kappa) + "," + fmt(r.zeta) + "," +
            std::to_string(r.seed) + "," + r.tag + "," + (r.procedure == 'D' ? fmt(r.I) : "") + "," +
            (r.procedure == 'D' ? fmt(r.strain) : "") + "," + status + "," + mu + "," + mue + "," + phi + "," + phie + "," +
            mus + "," + wall + "\n";
  }
  write_file_atomic(path, text);
}

int run_campaign(const CampaignArgs& a) {
  Campaign c = read_campaign(a.plan);
  if (a.jobs < 0) throw std::invalid_argument("--jobs must be >= 0 (0: the plan's campaign.jobs)");
  if (a.jobs > 0) c.jobs = a.jobs;
  std::string cost_path;  // a table named on the command line must be there; the default ones may be absent
  const CostTable cost = a.cost_tables.empty() ? choose_cost_table(default_cost_tables(), this_cpu(), cost_path)
                                               : choose_cost_table(a.cost_tables, this_cpu(), cost_path, "--cost-table");
  const auto [rank, size] = mpi_rank_size();
  const bool made_out = !fs::exists(c.out);
  fs::create_directories(c.out);
  const std::string summary = c.out + "/summary.csv";
  if (a.summary_only) {
    write_summary(c, summary);
    std::fprintf(stderr, "[campaign] %s written\n", summary.c_str());
    return 0;
  }
  const std::string exe = self_exe(), T = std::to_string(c.threads);
  // the tasks of this rank: packs first (each once), then the runs on them
  std::vector<Task> tasks;
  std::set<std::string> packs;
  std::map<std::string, int> pack_tasks;  // pack -> the index of the task that prepares it
  // a plan refused while its tasks are checked leaves no folder behind (an empty one it made is removed)
  struct RemoveIfRefused {
    const std::string& dir; bool armed;
    ~RemoveIfRefused() { if (armed) { std::error_code ec; fs::remove(dir, ec); } }
  } cleanup{c.out, made_out};
  for (std::size_t i : runs_of_rank(c, rank, size)) {
    const CampaignRun& r = c.runs[i];
    const std::string pcfg = c.out + "/" + r.pack() + ".cfg", pjson = c.out + "/" + r.pack() + ".json";
    if (packs.insert(r.pack()).second && !(nonempty(pcfg) && finished_result(pjson))) {
      Task p;
      p.name = r.pack();
      p.argv = {exe, "prepare", "--N", std::to_string(r.N), "--kappa", fmt(r.kappa), "--zeta", fmt(r.zeta), "--seed",
                std::to_string(r.seed), "--threads", T, "--out", pcfg, "--json"};
      if (r.procedure == 'O') p.argv.insert(p.argv.end(), r.options.begin(), r.options.end());
      p.out = pjson + ".tmp"; p.log = c.out + "/" + r.pack() + ".log"; p.json = pjson;
      CampaignRun o = r;
      o.procedure = 'O';
      p.estimate = cost.seconds(o, c.threads, parse_child(p.name, p.argv));
      pack_tasks[r.pack()] = static_cast<int>(tasks.size());
      tasks.push_back(p);
    }
    if (r.procedure == 'O') continue;
    const std::string name = r.name(), json_path = c.out + "/" + name + ".json", ck = c.out + "/ck_" + name + ".cfg";
    if (finished_result(json_path)) continue;
    Task t;
    t.name = name;
    if (const auto it = pack_tasks.find(r.pack()); it != pack_tasks.end()) t.pack_task = it->second;
    t.out = json_path + ".tmp"; t.log = c.out + "/" + name + ".log"; t.json = json_path;
    t.checkpoint = ck;
    std::vector<std::string> rest;
    if (r.procedure == 'D') {
      rest = {"--I", fmt(r.I), "--strain", fmt(r.strain), "--checkpoint-every", fmt(r.checkpoint_every), "--threads", T, "--json"};
      if (r.series) rest.insert(rest.end(), {"--series", c.out + "/" + name + ".series.csv"});
      t.remove_on_success = {ck, ck + ".samples"};
    } else {
      rest = {"--fail-strain", fmt(r.fail_strain), "--threads", T, "--table", c.out + "/" + name + ".csv", "--json"};
      t.remove_on_success = {ck, ck + ".static", ck + ".at_max"};
    }
    rest.insert(rest.end(), r.options.begin(), r.options.end());
    const std::string sub = r.procedure == 'D' ? "shear" : "static";
    t.argv = {exe, sub, "--from", pcfg, "--checkpoint", ck};
    t.argv_resume = {exe, sub, "--resume", ck};
    t.argv.insert(t.argv.end(), rest.begin(), rest.end());
    t.argv_resume.insert(t.argv_resume.end(), rest.begin(), rest.end());
    t.estimate = cost.seconds(r, c.threads, parse_child(t.name, t.argv));
    if (r.procedure == 'D' && nonempty(ck + ".samples")) {  // a resumed run costs what is left of its strain
      try {
        long start_step = 0;
        const auto done = read_samples(ck, start_step);
        if (!done.empty() && r.strain > 0) t.estimate *= std::clamp(1.0 - done.back().strain / r.strain, 0.0, 1.0);
      } catch (const std::exception&) {
        // an unreadable checkpoint: the run itself will say so when it starts; keep the whole estimate
      }
    }
    tasks.push_back(t);
  }
  cleanup.armed = false;
  double total = 0;
  bool unknown = false;
  for (const auto& t : tasks) {
    if (std::isfinite(t.estimate)) total += t.estimate;
    else unknown = true;
  }
  std::fprintf(stderr, "[campaign] %s: rank %d of %d, %zu run(s) in the plan, %zu task(s) to do here, %ld at a time, "
               "estimated %s%s of work (cost table %s)\n", a.plan.c_str(), rank, size, c.runs.size(), tasks.size(), c.jobs,
               duration(total).c_str(), unknown ? " + unknown" : "", cost.rows.empty() ? "missing" : cost_path.c_str());
  if (const std::string cpu = this_cpu(); !cost.machine.empty() && !cpu.empty() && cpu != cost.machine)
    std::fprintf(stderr, "[campaign] note: the cost table was measured on %s, this machine is %s: the estimates may be "
                 "off by the machines' ratio (docs/performance.md; OUT=docs/data/cost_table_NAME.csv scripts/cost_table.sh measures "
                 "this one, and the campaign then plans from it)\n",
                 cost.machine.c_str(), cpu.c_str());
  if (a.dry_run) {
    for (const auto& t : tasks) {
      const auto& argv = t.command();
      std::printf("%-32s est. %-8s %s", t.name.c_str(), duration(t.estimate).c_str(), argv[1].c_str());
      for (std::size_t k = 2; k < argv.size(); ++k) std::printf(" %s", argv[k].c_str());
      std::printf("\n");
    }
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  long running = 0;
  std::size_t finished = 0;
  double left = total;
  bool stopping = false;
  std::map<pid_t, std::size_t> by_pid;
  while (true) {
    if (!stopping)
      for (std::size_t i = 0; i < tasks.size() && running < c.jobs; ++i) {
        Task& t = tasks[i];
        if (t.done || t.pid) continue;
        // its pack failed (checked before waiting for the pack's JSON, which a failed pack never gets)
        if (t.pack_task >= 0 && tasks[t.pack_task].failed) { t.done = t.failed = true; ++finished; continue; }
        // a pack is ready when its JSON exists: only a successful prepare gets one (a failed one may leave its .cfg)
        if (t.pack_task >= 0 && !finished_result(tasks[t.pack_task].json)) continue;
        if (!take_lock(t)) {  // another campaign runs it: look again on the next pass
          if (!t.elsewhere) {
            std::fprintf(stderr, "[campaign] %s: another campaign runs it (its log %s is locked); not here\n", t.name.c_str(), t.log.c_str());
            if (std::isfinite(t.estimate)) left -= t.estimate;  // not this campaign's time
          }
          t.elsewhere = true;
          continue;
        }
        if (finished_result(t.json)) {  // finished by another campaign since this one started
          release_lock(t);
          t.done = true;
          ++finished;
          if (!t.elsewhere && std::isfinite(t.estimate)) left -= t.estimate;
          std::fprintf(stderr, "[campaign] %s was finished by another campaign\n", t.name.c_str());
          continue;
        }
        if (t.elsewhere && std::isfinite(t.estimate)) left += t.estimate;  // taken over: ours again
        t.elsewhere = false;
        t.pid = spawn(t);
        t.t0 = std::chrono::steady_clock::now();
        by_pid[t.pid] = i;
        ++running;
        std::fprintf(stderr, "[campaign] start %s (estimated %s; log %s)\n", t.name.c_str(), duration(t.estimate).c_str(), t.log.c_str());
      }
    if (running == 0) {
      // what is left: runs another campaign holds (theirs to finish), and runs of ours waiting for a
      // pack another campaign is making (wait for it: it either appears or its lock frees)
      bool waiting = false, left_elsewhere = false;
      for (const auto& t : tasks) {
        if (t.done || t.pid) continue;
        if (t.elsewhere) left_elsewhere = true;
        else waiting = true;
      }
      if (stopping || (!waiting && !left_elsewhere)) break;
      if (!waiting) {
        std::string list;
        for (const auto& t : tasks)
          if (!t.done && t.elsewhere) list += " " + t.name;
        std::fprintf(stderr, "[campaign] left to the other campaign(s) running them:%s\n", list.c_str());
        break;
      }
      bool pack_elsewhere = false;
      for (const auto& t : tasks)
        if (!t.done && !t.elsewhere && t.pack_task >= 0 && tasks[t.pack_task].elsewhere && !tasks[t.pack_task].done)
          pack_elsewhere = true;
      if (!pack_elsewhere) throw std::runtime_error("campaign: runs wait for packs that no task makes (internal error)");
      if (fl::interrupt_signal()) { stopping = true; continue; }
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      continue;
    }
    int st = 0;
    const pid_t pid = waitpid(-1, &st, stopping ? 0 : WNOHANG);
    if (pid == 0) {
      const int sig = fl::interrupt_signal();
      if (((a.stop_after > 0 && elapsed() > a.stop_after) || sig) && !stopping) {
        stopping = true;
        std::fprintf(stderr, "[campaign] %s: stopping the %ld running task(s); they save their checkpoints and resume "
                     "from them when the campaign is started again\n",
                     sig ? (fl::signal_name(sig) + " received").c_str() : "time limit reached", running);
        for (const auto& t : tasks)
          if (t.pid && !t.done) kill(t.pid, SIGTERM);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      continue;
    }
    if (pid < 0) break;
    const auto it = by_pid.find(pid);
    if (it == by_pid.end()) continue;
    Task& t = tasks[it->second];
    --running;
    t.done = true;
    t.pid = 0;
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t.t0).count();
    const bool succeeded = WIFEXITED(st) && WEXITSTATUS(st) == 0;
    std::error_code ec;
    if (!succeeded) fs::remove(t.out, ec);  // no partial result in place (a stopped run resumes; a failed one's log keeps the error)
    if (succeeded) {
      fs::rename(t.out, t.json, ec);
      if (ec) throw std::runtime_error("cannot rename " + t.out + " to " + t.json + ": " + ec.message());
      for (const auto& f : t.remove_on_success) fs::remove(f, ec);  // a leftover checkpoint is harmless
      ++finished;
      if (std::isfinite(t.estimate)) left -= t.estimate;
      std::fprintf(stderr, "[campaign] done %s in %s (estimated %s); %zu/%zu done, about %s left (ETA %s)\n", t.name.c_str(),
                   duration(w).c_str(), duration(t.estimate).c_str(), finished, tasks.size(),
                   duration(std::max(0.0, left) / double(c.jobs)).c_str(), clock_in(std::max(0.0, left) / double(c.jobs)).c_str());
    } else if (stopping || (WIFEXITED(st) && (WEXITSTATUS(st) == 128 + SIGINT || WEXITSTATUS(st) == 128 + SIGTERM))) {
      // stopped by a signal (it saved its checkpoint), not failed: resumes next time; start no more
      if (!stopping) {
        stopping = true;
        for (const auto& o : tasks)
          if (o.pid && !o.done) kill(o.pid, SIGTERM);
      }
      t.done = false;
      std::fprintf(stderr, "[campaign] stopped %s after %s\n", t.name.c_str(), duration(w).c_str());
    } else {
      t.failed = true;
      ++finished;
      std::fprintf(stderr, "[campaign] FAILED %s after %s (%s %d): see %s\n", t.name.c_str(), duration(w).c_str(),
                   WIFEXITED(st) ? "exit status" : "signal", WIFEXITED(st) ? WEXITSTATUS(st) : WTERMSIG(st), t.log.c_str());
    }
    release_lock(t);  // after the result is in place, so a campaign waiting for the lock sees it
  }
  if (rank == 0) write_summary(c, summary);
  std::vector<std::string> failed;
  for (const auto& t : tasks)
    if (t.failed) failed.push_back(t.name);
  if (!failed.empty()) {
    std::string list;
    for (const auto& f : failed) list += " " + f;
    throw std::runtime_error(std::to_string(failed.size()) + " task(s) failed:" + list + " (their logs are in " + c.out + ")");
  }
  if (stopping) {
    if (const int sig = fl::interrupt_signal())
      throw fl::Interrupted(sig, "the campaign stopped; the same command resumes it from the checkpoints");
    std::fprintf(stderr, "[campaign] stopped at the time limit; start it again to continue\n");
    return 3;
  }
  std::fprintf(stderr, "[campaign] rank %d finished its %zu task(s) in %s%s\n", rank, tasks.size(), duration(elapsed()).c_str(),
               rank == 0 ? ("; summary " + summary).c_str() : "");
  return 0;
}
}  // namespace

Subcommand campaign_command() {
  return {"campaign", "the runs of a TOML plan (procedures O, D, S), checkpointed and resumable, --jobs at a time; MPI-aware",
          [](CLI::App& app) -> Action {
            auto a = std::make_shared<CampaignArgs>();
            app.add_option("plan", a->plan, "campaign plan (TOML; docs/campaign.md)")->required();
            app.add_option("--jobs", a->jobs, "runs at a time (0: the plan's campaign.jobs)")->capture_default_str();
            app.add_option("--cost-table", a->cost_tables,
                           "measured costs for the estimates (scripts/cost_table.sh), repeatable: the one measured on this "
                           "machine's CPU is used, else the first (default: docs/data/cost_table.csv and "
                           "docs/data/cost_table_*.csv)");
            app.add_option("--stop-after", a->stop_after,
                           "stop the running tasks after this many seconds (exit status 3; they resume next time)")
                ->capture_default_str();
            app.add_flag("--dry-run", a->dry_run, "print the tasks with their estimated costs and commands; run nothing");
            app.add_flag("--summary", a->summary_only, "only (re)write OUT/summary.csv from the results present");
            return [a] { return run_campaign(*a); };
          }};
}

}  // namespace fl::granular::cli
