// Wall time spent in each stage of the beam tyre's evaluations (summed over all
// evaluations and commits since construction), so a user sees where a step goes
// without a profiler. One steady_clock read per stage per evaluation: a few tens of
// nanoseconds against evaluations of microseconds or more.
#pragma once

#include <array>
#include <chrono>

namespace bt::beamtire {

enum class Stage : int {
  rays = 0,    // sector culling, ray casts, candidate list
  radial,      // window build and the radial obstacle solve
  tangential,  // the tangential net solves a friction law requests
  friction,    // the friction law itself, without its net solves
  wrench,      // rim wrench, centre of pressure, patch extent
  jacobian,    // dQ/dq, dQ/dv (contact stiffness and the law's terms)
  soil,        // deformable soil: the column updates of commit() (footprints are built
               // under rays, the soil reaction is solved under radial)
  count
};

inline constexpr std::array<const char*, static_cast<int>(Stage::count)> kStageNames = {
    "rays", "radial_solve", "tangential_solve", "friction_law", "wrench", "jacobian", "soil"};

struct StageTimes {
  using Clock = std::chrono::steady_clock;
  std::array<double, static_cast<int>(Stage::count)> seconds{};  // (s) per stage
  long evaluations = 0;
  long jacobians = 0;  // times the jacobian stage ran

  double& operator[](Stage s) { return seconds[static_cast<int>(s)]; }
  double operator[](Stage s) const { return seconds[static_cast<int>(s)]; }
  double total_s() const {
    double t = 0.0;
    for (double v : seconds) t += v;
    return t;
  }
};

// Adds the time since construction (or the last lap) to one stage.
class StageClock {
 public:
  using Clock = std::chrono::steady_clock;
  explicit StageClock(StageTimes& t) : t_(t), last_(Clock::now()) {}
  void lap(Stage s) {
    const Clock::time_point now = Clock::now();
    t_[s] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  void restart() { last_ = Clock::now(); }

 private:
  StageTimes& t_;
  Clock::time_point last_;
};

}  // namespace bt::beamtire
