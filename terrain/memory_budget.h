// The memory budget (docs/scenario-reference.md, "Memory budget"): every size that comes
// from user input (tyre elements, grid nodes, soil cells, mesh triangles, sweep cases) is
// multiplied out in 64 bits and turned into a byte estimate before anything is allocated;
// past the limit the input is refused with the keys, the count and the estimate. The limit
// is the machine's physical memory unless --max-memory-gb or [scenario] max_memory_gb set
// it. terrain/ is the lowest folder, so every reader can use the one check here.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace bt::terrain {

// The input asks for more memory (or more items) than allowed. Bad input: exit status 2.
class MemoryBudgetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// sysconf(_SC_PHYS_PAGES) x sysconf(_SC_PAGESIZE).
std::uint64_t physical_memory_bytes();

struct MemoryBudget {
  double limit_bytes = 0.0;
  std::string source;  // why this limit, for the message: "physical memory", "--max-memory-gb 2"
  std::string hint = "raise with --max-memory-gb or [scenario] max_memory_gb";
  // The machine's physical memory.
  static MemoryBudget physical();
  // gib > 0: that many GiB (2^30 bytes), named by `source`; gib == 0: physical().
  static MemoryBudget gib(double gib, const std::string& source);
  // The same limit divided among `share` simultaneous users (a sweep's --jobs).
  MemoryBudget divided(int share) const;
};

// One factor of a count: what it is (a key and where it was set) and its value.
struct SizeFactor {
  std::string name;
  std::uint64_t value = 0;
};

// A count of items and the memory they need, for check_size().
struct SizeRequest {
  std::string context;              // prefix of the message, e.g. the scenario file
  std::vector<SizeFactor> factors;  // multiplied out (saturating at 2^64 - 1)
  std::string count_text;           // instead of the factors, when the count is not a product
  std::uint64_t count = 0;          // used with count_text
  std::string unit;                 // "elements", "cells", "cases", ...
  std::string unit_one;             // its singular, for "per element"
  double total_bytes = 0.0;         // the estimate for the whole count
  // A hard cap on the count (e.g. 32-bit element indices), with the reason for it.
  std::uint64_t max_count = UINT64_MAX;
  std::string max_count_reason;
};

// Product of the values in 64 bits; UINT64_MAX when it overflows.
std::uint64_t saturating_product(const std::vector<SizeFactor>& factors);
std::uint64_t saturating_multiply(std::uint64_t a, std::uint64_t b);

// The count of the request (the product of its factors, or `count`).
std::uint64_t request_count(const SizeRequest& r);

// Throws MemoryBudgetError when the count exceeds max_count or total_bytes exceeds the
// budget, e.g. "pull.toml: tyre.n_circ (pull.toml:12) × tyre.n_lat (--set) = 100000000 ×
// 100000 = 1e13 elements need about 2.4 PB (estimate 240 B per element) — more than the
// 23.4 GiB limit (physical memory; raise with --max-memory-gb or [scenario] max_memory_gb)".
void check_size(const MemoryBudget& budget, const SizeRequest& r);

// "2.4 PB", "512 kB": decimal units, 2 significant digits past 10.
std::string human_bytes(double bytes);
// "23.4 GiB".
std::string human_gib(double bytes);
// Exact below 1e10, else "1e13" / "2.5e+19"-free short form ("2.5e19").
std::string count_text(std::uint64_t n);

}  // namespace bt::terrain
