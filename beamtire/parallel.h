// OpenMP bookkeeping of the beam tyre: which work runs in parallel and a counter that
// proves it did (tests fail when the parallel path silently stays serial).
//
// Every parallel decomposition of the tyre depends only on the problem (block and chunk
// sizes are constants or functions of the window), never on the number of threads, and
// every reduction combines the per-block results in a fixed order: 1 and 2 threads give
// bit-identical results.
#pragma once

namespace bt::beamtire::parallel {

// Contact elements per chunk of the wrench and Jacobian sums: each chunk is summed in
// element order, the chunk sums then in chunk order. Below one chunk the sums are the
// plain serial loops.
inline constexpr int kSumChunk = 2048;

// What a parallel region works on.
enum class Region : int { net_solve = 0, element_loop = 1 };

// Called inside every parallel region of the tyre (acts on thread 0 only): counts the
// regions that ran with a team of two or more threads.
void note_region(Region r);
// Regions of kind r entered with >= 2 threads since the program started (all tyres).
long regions_entered(Region r);

// f(k) for k = 0 .. n-1: in a parallel loop (static schedule) when `parallel`, else a
// plain loop without entering an OpenMP region (whose fork costs about a microsecond
// even with one thread, more than a small patch's whole stage).
template <class F>
void for_each(long n, bool parallel, F&& f) {
  if (!parallel) {
    for (long k = 0; k < n; ++k) f(k);
    return;
  }
#pragma omp parallel for schedule(static)
  for (long k = 0; k < n; ++k) {
    if (k == 0) note_region(Region::element_loop);
    f(k);
  }
}

}  // namespace bt::beamtire::parallel
