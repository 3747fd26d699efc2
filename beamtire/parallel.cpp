#include "beamtire/parallel.h"

#include <atomic>

namespace bt::beamtire::parallel {
namespace {
std::atomic<long> g_regions[static_cast<int>(Region::count)];
std::atomic<long> g_forks;
}  // namespace

void note_region(Region r) {
  g_regions[static_cast<int>(r)].fetch_add(1, std::memory_order_relaxed);
}

long regions_entered(Region r) {
  return g_regions[static_cast<int>(r)].load(std::memory_order_relaxed);
}

void note_fork() {
  g_forks.fetch_add(1, std::memory_order_relaxed);
}

long regions_forked() {
  return g_forks.load(std::memory_order_relaxed);
}

}  // namespace bt::beamtire::parallel
