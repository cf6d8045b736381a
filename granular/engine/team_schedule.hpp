#pragma once
// How a thread team runs its next segment of steps (Engine::run with threads > 1): together, or
// thread 0 alone playing every worker in turn while the others sleep — the same arithmetic in
// the same order, so the same bits. It times both and keeps the faster: together wins on idle
// cores; alone wins when another process shares them (a partner off its core stalls every
// barrier: measured 1.9x the one-thread time beside one CPU-bound process at N = 4000).
//   warm-up  16 steps together, timed only to size the probes;
//   probes   ~25 ms of steps each way (16 to 1024 steps);
//   hold     the favourite for 4 probes' worth of steps, then the other one probe long to see
//            whether the machine changed; each confirmation doubles the hold (to 640 probes), so
//            a long run spends < 1 % of its steps in the slower way, and a wrong first verdict (a
//            probe that landed on the core another process held) costs a few probes, not a run
//            (measured on an Intel VM beside a busy process: one solo probe at 1.5x the team's
//            time, then the team held for 40 probes at 1.4x the solo time).
// A program may fix the choice (backend.hpp; granular: FRICTIONLESS_TEAM=team|solo; auto: the default).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fl::granular {

class TeamSchedule {
public:
  enum class Policy { Auto, Team, Solo };
  struct Segment { bool solo; long len; };

  static Policy policy_named(const std::string& p) {
    if (p == "auto") return Policy::Auto;
    if (p == "team") return Policy::Team;
    if (p == "solo") return Policy::Solo;
    throw std::invalid_argument("the team policy must be auto, team or solo, got '" + p + "'");
  }

  // the next segment of at most left steps
  Segment next(long left, Policy policy) {
    Segment s{false, 0};
    if (policy != Policy::Auto) s = {policy == Policy::Solo, 4096};
    else if (probe_ == 0) s = {false, kWarmup};
    else if (per_step_[0] < 0) s = {false, probe_};
    else if (per_step_[1] < 0) s = {true, probe_};
    else if (held_ >= hold_) s = {!favourite(), probe_};
    else s = {favourite(), hold_ - held_};
    s.len = std::min(left, s.len);
    return s;
  }
  // the wall time of the segment next() gave
  void record(const Segment& s, double wall_s) {
    if (s.len <= 0) return;
    const double per = wall_s / double(s.len);
    if (probe_ == 0) {
      probe_ = std::clamp(long(std::lround(kProbeSeconds / std::max(per, 1e-9))), 16L, 1024L);
      hold_ = kFirstHold * probe_;
      return;
    }
    const bool timed = per_step_[0] >= 0 && per_step_[1] >= 0;
    const bool fav = favourite();
    if (timed && s.solo != fav) {  // a probe of the other way: the favourite confirmed or replaced
      per_step_[s.solo] = per;
      held_ = 0;
      hold_ = favourite() == fav ? std::min(2 * hold_, kLongestHold * probe_) : kFirstHold * probe_;
      return;
    }
    if (s.len >= probe_ / 2) per_step_[s.solo] = per;  // a short tail is no measurement
    if (timed) held_ += s.len;
  }
  // solo only when clearly faster (15 %: a segment with one more list build than the other, or a
  // cold cache, is not a shared machine, which makes solo ~2x faster)
  bool favourite() const { return per_step_[0] >= 0 && per_step_[1] >= 0 && per_step_[1] < 0.85 * per_step_[0]; }

private:
  static constexpr long kWarmup = 16;
  static constexpr long kFirstHold = 4, kLongestHold = 640;  // in probes
  static constexpr double kProbeSeconds = 0.025;
  double per_step_[2] = {-1, -1};  // seconds per step: together, alone (-1: not yet timed)
  long probe_ = 0;                 // steps per probe (0: before the warm-up)
  long hold_ = 0, held_ = 0;       // steps the favourite runs between probes, and has run
};

}  // namespace fl::granular
