#include "beamtire/parallel.h"

#include <atomic>

namespace bt::beamtire::parallel {
namespace {
std::atomic<long> g_regions[static_cast<int>(Region::count)];
}

void note_region(Region r) {
  if (omp_get_thread_num() == 0 && omp_get_num_threads() > 1)
    g_regions[static_cast<int>(r)].fetch_add(1, std::memory_order_relaxed);
}

long regions_entered(Region r) {
  return g_regions[static_cast<int>(r)].load(std::memory_order_relaxed);
}

}  // namespace bt::beamtire::parallel
