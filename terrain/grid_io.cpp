#include "terrain/grid_io.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <map>
#include <sstream>
#include <string_view>
#include <vector>

#include "terrain/text_io.h"

namespace bt::terrain {
namespace {

using text::lower;
using text::parse_double;
using text::split_ws;

[[noreturn]] void fail(const std::string& path, long line, const std::string& what) {
  text::fail_at<GridFormatError>(path, line, what);
}

double finite_number(const std::string& path, long line, const std::string& tok,
                     const std::string& what) {
  double v = 0.0;
  if (!parse_double(tok, v)) fail(path, line, what + ": '" + tok + "' is not a number");
  if (!std::isfinite(v)) fail(path, line, what + ": '" + tok + "' is not finite (NaN or inf)");
  return v;
}

HeightGrid build(const std::string& path, int nx, int ny, double x0, double y0, double dx,
                 double dy, std::vector<double> h) {
  try {
    return HeightGrid(nx, ny, x0, y0, dx, dy, std::move(h));
  } catch (const std::invalid_argument& e) {
    fail(path, 0, e.what());
  }
}

std::string read_grid_file(const std::string& path) {
  try {
    return text::read_file(path, "heightfield file");
  } catch (const std::runtime_error& e) {
    throw GridFormatError(e.what());
  }
}

// The header keywords with their values and lines.
struct AscHeader {
  std::map<std::string, std::pair<double, long>> values;
  const std::string* path = nullptr;
  bool has(const char* k) const { return values.count(k) > 0; }
  long line(const char* k) const { return has(k) ? values.at(k).second : 0; }
  double get(const char* k) const {
    auto it = values.find(k);
    if (it == values.end()) fail(*path, 0, std::string("missing header keyword '") + k + "'");
    return it->second.first;
  }
};

constexpr double kMaxGridSide = 1e8;  // columns or rows

// Refuses nx x ny nodes beyond the budget or the int node index (HeightGrid indexes
// i + nx j); `names` are the two factors as the file names them.
void check_nodes(const std::string& path, long line, const MemoryBudget& budget, const char* name_x,
                 const char* name_y, std::uint64_t nx, std::uint64_t ny,
                 double extra_per_column_B) {
  SizeRequest r;
  r.factors = {{name_x, nx}, {name_y, ny}};
  r.unit = "nodes";
  r.unit_one = "node";
  r.total_bytes = kGridBytesPerNode * static_cast<double>(nx) * static_cast<double>(ny) +
                  extra_per_column_B * static_cast<double>(nx);
  r.max_count = INT_MAX;
  r.max_count_reason = "nodes a grid can index; crop or resample it";
  try {
    check_size(budget, r);
  } catch (const MemoryBudgetError& e) {
    fail(path, line, e.what());
  }
}

std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// ncols or nrows: a whole number from 1 to kMaxGridSide.
int grid_count(const AscHeader& h, const char* key) {
  const double v = h.get(key);
  if (v != std::floor(v) || v < 1) {
    fail(*h.path, h.line(key),
         std::string(key) + " must be a positive whole number of cells, got " + number_text(v));
  }
  if (v > kMaxGridSide) {
    fail(*h.path, h.line(key),
         std::string(key) + " = " + std::to_string(static_cast<long long>(v)) +
             " is more than the 100000000 a grid side may have; crop or resample the grid");
  }
  return static_cast<int>(v);
}

}  // namespace

HeightGrid load_esri_ascii(const std::string& path, const MemoryBudget& budget) {
  return parse_esri_ascii(read_grid_file(path), path, budget);
}

HeightGrid parse_esri_ascii(const std::string& file_text, const std::string& path,
                            const MemoryBudget& budget) {
  text::LineCursor lines(file_text);
  AscHeader header;
  header.path = &path;
  std::string_view line;
  std::vector<std::string> first_row;  // the first data line, read while looking for the header end
  // Header: keyword/value pairs until the first line that starts with a number.
  while (lines.next(line)) {
    auto tok = split_ws(line);
    if (tok.empty()) continue;
    double probe = 0.0;
    if (parse_double(tok[0], probe)) {
      first_row = std::move(tok);
      break;
    }
    const long lineno = lines.number();
    if (tok.size() != 2) fail(path, lineno, "expected a header line 'keyword value'");
    const std::string key = lower(tok[0]);
    static const char* known[] = {"ncols",     "nrows",       "xllcorner", "xllcenter",
                                  "yllcorner", "yllcenter",   "cellsize",  "dx",
                                  "dy",        "nodata_value"};
    if (std::find(std::begin(known), std::end(known), key) == std::end(known)) {
      fail(path, lineno, "unknown header keyword '" + tok[0] + "'");
    }
    if (header.values.count(key)) fail(path, lineno, "duplicate header keyword '" + tok[0] + "'");
    header.values[key] = {finite_number(path, lineno, tok[1], key), lineno};
  }
  const int ncols = grid_count(header, "ncols");
  const int nrows = grid_count(header, "nrows");
  // A row's tokens are held as strings while it is parsed.
  check_nodes(path, header.line("ncols"), budget, "ncols", "nrows",
              static_cast<std::uint64_t>(ncols), static_cast<std::uint64_t>(nrows),
              sizeof(std::string));
  double dx = 0.0, dy = 0.0;
  if (header.has("cellsize")) {
    if (header.has("dx") || header.has("dy"))
      fail(path, header.line("cellsize"), "give either cellsize or dx/dy, not both");
    dx = dy = header.get("cellsize");
  } else {
    dx = header.get("dx");
    dy = header.get("dy");
  }
  const bool xcorner = header.has("xllcorner"), ycorner = header.has("yllcorner");
  if (xcorner == header.has("xllcenter"))
    fail(path, 0, "give exactly one of xllcorner and xllcenter");
  if (ycorner == header.has("yllcenter"))
    fail(path, 0, "give exactly one of yllcorner and yllcenter");
  const double x0 = xcorner ? header.get("xllcorner") + 0.5 * dx : header.get("xllcenter");
  const double y0 = ycorner ? header.get("yllcorner") + 0.5 * dy : header.get("yllcenter");
  const bool has_nodata = header.has("nodata_value");
  const double nodata = has_nodata ? header.get("nodata_value") : 0.0;

  // Rows in file order (northmost first); memory grows with the data actually present,
  // not with what the header claims.
  std::vector<double> rows_north_first;
  long row = 0;
  bool pending = !first_row.empty();
  while (pending || lines.next(line)) {
    const auto tok = pending ? std::move(first_row) : split_ws(line);
    pending = false;
    if (tok.empty()) continue;
    const long lineno = lines.number();
    if (row >= nrows) fail(path, lineno, "more data rows than nrows = " + std::to_string(nrows));
    if (static_cast<long>(tok.size()) != ncols) {
      fail(path, lineno,
           "row has " + std::to_string(tok.size()) + " values, ncols = " + std::to_string(ncols));
    }
    for (int i = 0; i < ncols; ++i) {
      const std::string& t = tok[static_cast<std::size_t>(i)];
      double v = 0.0;
      if (!parse_double(t, v)) {
        fail(path, lineno, "column " + std::to_string(i + 1) + ": '" + t + "' is not a number");
      }
      if (!std::isfinite(v)) {
        fail(path, lineno, "column " + std::to_string(i + 1) + ": height is NaN or inf");
      }
      if (has_nodata && v == nodata) {
        fail(path, lineno,
             "column " + std::to_string(i + 1) +
                 ": NODATA cell; a contact heightfield must be complete (fill the hole first)");
      }
      rows_north_first.push_back(v);
    }
    ++row;
  }
  if (row < nrows) {
    fail(path, lines.number(),
         "file ends after " + std::to_string(row) + " data rows, nrows = " + std::to_string(nrows));
  }
  // Node (i, j) with j = 0 southmost.
  std::vector<double> h(rows_north_first.size());
  const std::size_t nc = static_cast<std::size_t>(ncols);
  for (std::size_t r = 0; r < static_cast<std::size_t>(nrows); ++r) {
    const std::size_t j = static_cast<std::size_t>(nrows) - 1 - r;
    std::copy_n(rows_north_first.begin() + static_cast<std::ptrdiff_t>(r * nc), nc,
                h.begin() + static_cast<std::ptrdiff_t>(j * nc));
  }
  return build(path, ncols, nrows, x0, y0, dx, dy, std::move(h));
}

HeightGrid load_csv_grid(const std::string& path, double x0_m, double y0_m, double dx_m,
                         double dy_m, const MemoryBudget& budget) {
  return parse_csv_grid(read_grid_file(path), path, x0_m, y0_m, dx_m, dy_m, budget);
}

HeightGrid parse_csv_grid(const std::string& file_text, const std::string& path, double x0_m,
                          double y0_m, double dx_m, double dy_m, const MemoryBudget& budget) {
  // At most one row per line: the first row's length times the line count bounds the grid.
  const auto lines_in_file =
      static_cast<std::uint64_t>(std::count(file_text.begin(), file_text.end(), '\n')) + 1;
  text::LineCursor lines(file_text);
  std::vector<double> h;
  std::string_view line;
  int nx = -1, ny = 0;
  while (lines.next(line)) {
    const std::string t = text::trim(line);
    if (t.empty() || t[0] == '#') continue;
    const long lineno = lines.number();
    const std::vector<std::string> cells = text::split_csv(t);
    if (nx < 0) {
      check_nodes(path, lineno, budget, "columns of the first row", "lines of the file",
                  cells.size(), lines_in_file, sizeof(std::string));
      nx = static_cast<int>(cells.size());
    }
    if (static_cast<int>(cells.size()) != nx) {
      fail(path, lineno,
           "row has " + std::to_string(cells.size()) + " values, the first row has " +
               std::to_string(nx));
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      h.push_back(finite_number(path, lineno, cells[i], "column " + std::to_string(i + 1)));
    }
    ++ny;
  }
  if (nx < 0) fail(path, lines.number(), "no data rows");
  return build(path, nx, ny, x0_m, y0_m, dx_m, dy_m, std::move(h));
}

}  // namespace bt::terrain
