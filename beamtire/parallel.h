// OpenMP bookkeeping of the beam tyre: which work runs in parallel and a counter that
// proves it did (tests fail when the parallel path silently stays serial).
//
// Every parallel decomposition of the tyre depends only on the problem (block and chunk
// sizes are constants or functions of the window), never on the number of threads, and
// every reduction combines the per-block results in a fixed order: 1, 2 and 4 threads
// give bit-identical results, and so does a tyre evaluated inside an outer team (a
// vehicle's loop over its wheels), where the same blocks run serially in order.
#pragma once

#include <omp.h>

#include <exception>

namespace bt::beamtire::parallel {

// Contact elements per chunk of the wrench and Jacobian sums: each chunk is summed in
// element order, the chunk sums then in chunk order. Below one chunk the sums are the
// plain serial loops. Small enough that two threads get even shares of a 17k-element
// tyre's patch (about 1,400 contact elements: 12 chunks, not 3).
inline constexpr int kSumChunk = 128;
// Rays per block of the parallel ray cast (each block cast and sorted into candidates
// in ray order).
inline constexpr int kRayBlock = 128;

// What a parallel region works on: one kind per stage of an evaluation.
enum class Region : int {
  net_solve = 0,  // free runs of the radial and tangential net solves
  rays,           // ray casts and the candidate list
  frames,         // contact frames and normal reactions after the radial solve
  friction,       // the contact elements handed to the friction law
  wrench,         // rim wrench, centre of pressure, patch extent
  jacobian,       // dQ/dq of the contact set
  soil_solve,     // the radial net solve on soil (its coloured sweeps and reactions)
  soil,           // soil candidates and their spans (the ray batches on soil)
  soil_prepare,   // the spans' weights over an evaluation's candidate set
  soil_state,     // soil element states after the radial solve
  soil_commit,    // the soil columns' new states in commit
  soil_jacobian,  // the soil Jacobian: the patch system's rows, its solve, the sums
  tangential,     // a tangential solve's per-element set-up, read-back and scaling
  count
};

// Counts one stage region of kind r that ran with a team of two or more threads: a fork
// of its own, or a stage handed to the evaluation's team (Crew).
void note_region(Region r);
// Regions of kind r entered with >= 2 threads since the program started (all tyres).
long regions_entered(Region r);
// Counts one OpenMP parallel region forked by the tyre (any team size).
void note_fork();
// OpenMP parallel regions the tyre forked since the program started: an evaluation
// forks at most one (evaluation() below), a stage outside it one per team.
long regions_forked();

class Crew;
namespace detail {
// The crew whose leader is this thread, while it runs the evaluation's serial code
// between stages (null on the crew's other threads and inside a stage).
inline thread_local Crew* t_crew = nullptr;
}  // namespace detail

// Whether a stage may run through team(true, ...): on an evaluation's leader between
// stages (the crew's threads), or outside any parallel region with more than one thread
// available (inside an outer team, or inside a stage, everything runs serially).
inline bool team_available() {
  if (detail::t_crew) return true;  // (a crew of one runs its stages serially)
  return !omp_in_parallel() && omp_get_max_threads() > 1;
}

// Whether a stage runs its blocks over a team: the tyre is at least
// parallel_min_elements large (`big`), the stage has more than one block and a team is
// available (team_available). Inside an outer team the stage runs its blocks serially, in
// the same order: forking there would only oversubscribe.
inline bool use_team(bool big, long blocks) {
  return big && blocks > 1 && team_available();
}

// One thread of a team (size 1: the calling thread alone).
struct Team {
  int id = 0, size = 1;
  // The contiguous share [lo, hi) of n items of this thread (static split).
  long lo(long n) const { return n * id / size; }
  long hi(long n) const { return n * (id + 1) / size; }
  // The share of n items in whole chunks of `chunk` items: [chunk_lo, chunk_hi). The
  // contact-set stages of the friction law and the tangential solve all split this way,
  // so a thread works on the same elements in each of them.
  long chunk_lo(long n, long chunk) const { return clamp(lo((n + chunk - 1) / chunk) * chunk, n); }
  long chunk_hi(long n, long chunk) const { return clamp(hi((n + chunk - 1) / chunk) * chunk, n); }
  bool leader() const { return id == 0; }
  static long clamp(long k, long n) { return k < n ? k : n; }
  void barrier() const {
    if (size > 1) {
#pragma omp barrier
    }
  }
};

// The team of one evaluation (evaluation()): its leader runs the evaluation's serial
// code; each stage's team() hands the stage to the other threads, which wait at a barrier
// between stages. A stage costs two barriers instead of a fork and a join.
class Crew {
 public:
  int size() const { return size_; }
  void set_size(int n) { size_ = n; }

  // f(Team) on every thread of the crew; called by the leader between stages. A stage
  // must not throw between its own barriers (the stages report errors through flags
  // after the team); an exception at its end is rethrown here on the leader.
  template <class F>
  void run(F& f) {
    call_ = [](void* fn, const Team& t) { (*static_cast<F*>(fn))(t); };
    fn_ = &f;
    detail::t_crew = nullptr;  // helpers called inside the stage run serially
#pragma omp barrier
    work(Team{0, size_});
#pragma omp barrier
    detail::t_crew = this;
    if (error_) {
      std::exception_ptr e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
  }
  // The other threads: every stage the leader hands out, until finish().
  void serve(int id) {
    for (;;) {
#pragma omp barrier
      if (!call_) return;
      work(Team{id, size_});
#pragma omp barrier
    }
  }
  // The leader, at the end of the evaluation: releases the other threads.
  void finish() {
    call_ = nullptr;
#pragma omp barrier
  }

 private:
  void work(const Team& t) {
    try {
      call_(fn_, t);
    } catch (...) {
#pragma omp critical(bt_beamtire_crew)
      if (!error_) error_ = std::current_exception();
    }
  }
  int size_ = 1;
  void (*call_)(void*, const Team&) = nullptr;
  void* fn_ = nullptr;
  std::exception_ptr error_;
};

// The threads of the team that team(true, ...) runs on (scratch per thread is sized by it).
inline int team_threads() {
  return detail::t_crew ? detail::t_crew->size() : omp_get_max_threads();
}

// Runs f(Team) on every thread of one team when `parallel`, else once on the calling
// thread without entering an OpenMP region (whose fork costs about a microsecond even
// with one thread, more than a small patch's whole stage). Inside an evaluation (its
// leader between stages) the team is the evaluation's crew, without a fork. f splits its
// loops with Team::lo / hi over problem-sized blocks and combines block results on the
// leader after a barrier, so both paths compute the same numbers.
template <class F>
void team(bool parallel, Region r, F&& f) {
  if (!parallel) {
    f(Team{});
    return;
  }
  if (Crew* c = detail::t_crew) {
    if (c->size() > 1) note_region(r);
    c->run(f);
    return;
  }
#pragma omp parallel
  {
    if (omp_get_thread_num() == 0) {
      note_fork();
      if (omp_get_num_threads() > 1) note_region(r);
    }
    f(Team{omp_get_thread_num(), omp_get_num_threads()});
  }
}

// f(k) for k = 0 .. n-1, split statically over a team when `parallel`.
template <class F>
void for_each(long n, bool parallel, Region r, F&& f) {
  team(parallel, r, [&](const Team& t) {
    const long k1 = t.hi(n);
    for (long k = t.lo(n); k < k1; ++k) f(k);
  });
}

// f(k) for k = 0 .. n-1 of a contact set, each thread taking its whole chunks of
// kSumChunk elements (Team::chunk_lo / hi): the split of every contact-set stage.
template <class F>
void for_each_chunked(long n, bool parallel, Region r, F&& f) {
  team(parallel, r, [&](const Team& t) {
    const long k1 = t.chunk_hi(n, kSumChunk);
    for (long k = t.chunk_lo(n, kSumChunk); k < k1; ++k) f(k);
  });
}

// body() with one team for all its stages when `parallel` (the tyre is big, a team is
// available and this thread is not inside another parallel region): one OpenMP region,
// body on its leader, every team() inside body handed to the crew. An exception from
// body releases the crew and is rethrown after the region. A region that gets a team of
// one runs body's stages serially, in the same blocks.
template <class F>
void evaluation(bool parallel, F&& body) {
  if (!parallel || detail::t_crew || omp_in_parallel()) {
    body();
    return;
  }
  std::exception_ptr error;
  Crew crew;
#pragma omp parallel
  {
    const int id = omp_get_thread_num();
    if (id == 0) {
      note_fork();
      crew.set_size(omp_get_num_threads());
    }
#pragma omp barrier
    if (id == 0) {
      // A team of one (the runtime may give one) is a crew of one: its stages run
      // serially, without forking regions of their own.
      detail::t_crew = &crew;
      try {
        body();
      } catch (...) {
        error = std::current_exception();
      }
      detail::t_crew = nullptr;
      crew.finish();
    } else {
      crew.serve(id);
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace bt::beamtire::parallel
