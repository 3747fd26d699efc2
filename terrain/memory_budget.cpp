#include "terrain/memory_budget.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace bt::terrain {

namespace {
constexpr double kGiB = 1073741824.0;

std::string short_number(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  std::string s = buf;
  // "1e+13" -> "1e13", "2.5e-05" stays readable as "2.5e-5".
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    const bool neg = !ex.empty() && ex[0] == '-';
    if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) ex.erase(0, 1);
    while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
    s = mant + "e" + (neg ? "-" : "") + ex;
  }
  return s;
}
}  // namespace

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return saturating_multiply(static_cast<std::uint64_t>(pages), static_cast<std::uint64_t>(page));
}

MemoryBudget MemoryBudget::physical() {
  MemoryBudget b;
  b.limit_bytes = static_cast<double>(physical_memory_bytes());
  // Unknown (sysconf failed): no limit rather than refusing everything.
  if (!(b.limit_bytes > 0.0)) b.limit_bytes = INFINITY;
  b.source = "physical memory";
  return b;
}

MemoryBudget MemoryBudget::gib(double gib, const std::string& source) {
  if (!(gib > 0.0)) return physical();
  MemoryBudget b;
  b.limit_bytes = gib * kGiB;
  b.source = source;
  return b;
}

MemoryBudget MemoryBudget::divided(int share) const {
  if (share <= 1) return *this;
  MemoryBudget b = *this;
  b.limit_bytes /= share;
  b.source += ", shared by " + std::to_string(share) + " jobs";
  return b;
}

std::uint64_t saturating_multiply(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) return UINT64_MAX;
  return r;
}

std::uint64_t saturating_product(const std::vector<SizeFactor>& factors) {
  std::uint64_t n = 1;
  for (const SizeFactor& f : factors) n = saturating_multiply(n, f.value);
  return n;
}

std::uint64_t request_count(const SizeRequest& r) {
  return r.factors.empty() ? r.count : saturating_product(r.factors);
}

std::string human_bytes(double b) {
  static const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB", "ZB", "YB"};
  int k = 0;
  while (b >= 1000.0 && k < 8) {
    b /= 1000.0;
    ++k;
  }
  return short_number(b, b >= 100.0 ? 3 : 2) + " " + units[k];
}

std::string human_gib(double bytes) {
  if (!std::isfinite(bytes)) return "unlimited";
  return short_number(bytes / kGiB, 3) + " GiB";
}

std::string count_text(std::uint64_t n) {
  if (n == UINT64_MAX) return "more than 1.8e19";
  if (n < 10'000'000'000ULL) return std::to_string(n);
  return short_number(static_cast<double>(n), 3);
}

void check_size(const MemoryBudget& budget, const SizeRequest& r) {
  const std::uint64_t n = request_count(r);
  const bool too_many = n > r.max_count;
  const bool too_big = !(r.total_bytes <= budget.limit_bytes);
  if (!too_many && !too_big) return;
  std::ostringstream m;
  if (!r.context.empty()) m << r.context << ": ";
  if (!r.factors.empty()) {
    std::string names, values;
    for (const SizeFactor& f : r.factors) {
      names += (names.empty() ? "" : " × ") + f.name;
      values += (values.empty() ? "" : " × ") + std::to_string(f.value);
    }
    m << names;
    if (r.factors.size() > 1) m << " = " << values;
  } else {
    m << r.count_text;
  }
  m << " = " << count_text(n) << " " << r.unit;
  if (!too_big) {
    m << ": more than the " << count_text(r.max_count) << " " << r.max_count_reason;
    throw MemoryBudgetError(m.str());
  }
  const double per = n > 0 ? r.total_bytes / static_cast<double>(n) : r.total_bytes;
  // Whole bytes from 100 up ("1130 B", not "1.13e3 B").
  char per_text[64];
  std::snprintf(per_text, sizeof per_text, per >= 100.0 ? "%.0f" : "%.3g", per);
  m << " need about " << human_bytes(r.total_bytes) << " (estimate " << per_text << " B per "
    << r.unit_one << ") — more than the " << human_gib(budget.limit_bytes) << " limit ("
    << budget.source << "; " << budget.hint << ")";
  throw MemoryBudgetError(m.str());
}

}  // namespace bt::terrain
