#include "beamtire/parallel.h"

#include <omp.h>

#include <atomic>

namespace bt::beamtire::parallel {
namespace {
std::atomic<long> g_regions{0};
}

void note_region() {
  if (omp_get_thread_num() == 0 && omp_get_num_threads() > 1)
    g_regions.fetch_add(1, std::memory_order_relaxed);
}

long regions_entered() { return g_regions.load(std::memory_order_relaxed); }

}  // namespace bt::beamtire::parallel
