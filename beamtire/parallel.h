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

namespace bt::beamtire::parallel {

// Contact elements per chunk of the wrench and Jacobian sums: each chunk is summed in
// element order, the chunk sums then in chunk order. Below one chunk the sums are the
// plain serial loops.
inline constexpr int kSumChunk = 512;
// Rays per block of the parallel ray cast (each block cast and sorted into candidates
// in ray order).
inline constexpr int kRayBlock = 512;

// What a parallel region works on: one kind per stage of an evaluation.
enum class Region : int {
  net_solve = 0,  // free runs of the radial and tangential net solves
  rays,           // ray casts and the candidate list
  frames,         // contact frames and normal reactions after the radial solve
  friction,       // the contact elements handed to the friction law
  wrench,         // rim wrench, centre of pressure, patch extent
  jacobian,       // dQ/dq of the contact set
  count
};

// Called inside every parallel region of the tyre (acts on thread 0 only): counts the
// regions that ran with a team of two or more threads.
void note_region(Region r);
// Regions of kind r entered with >= 2 threads since the program started (all tyres).
long regions_entered(Region r);

// Whether a stage forks a team: the tyre is at least parallel_min_elements large
// (`big`), the stage has more than one block, more than one thread is available and the
// caller is not already inside a parallel region (inside an outer team the stage runs
// its blocks serially, in the same order: forking there would only oversubscribe).
inline bool use_team(bool big, long blocks) {
  return big && blocks > 1 && !omp_in_parallel() && omp_get_max_threads() > 1;
}

// One thread of a team (size 1: the calling thread alone).
struct Team {
  int id = 0, size = 1;
  // The contiguous share [lo, hi) of n items of this thread (static split).
  long lo(long n) const { return n * id / size; }
  long hi(long n) const { return n * (id + 1) / size; }
  bool leader() const { return id == 0; }
  void barrier() const {
    if (size > 1) {
#pragma omp barrier
    }
  }
};

// Runs f(Team) on every thread of one team when `parallel`, else once on the calling
// thread without entering an OpenMP region (whose fork costs about a microsecond even
// with one thread, more than a small patch's whole stage). f splits its loops with
// Team::lo / hi over problem-sized blocks and combines block results on the leader
// after a barrier, so both paths compute the same numbers.
template <class F>
void team(bool parallel, Region r, F&& f) {
  if (!parallel) {
    f(Team{});
    return;
  }
#pragma omp parallel
  {
    note_region(r);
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

}  // namespace bt::beamtire::parallel
