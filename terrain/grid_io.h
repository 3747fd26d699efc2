// Heightfield files: ESRI ASCII grid (.asc) and a plain CSV grid of heights.
// Errors name the file and line (GridFormatError); a grid that parses but is not a
// usable heightfield (NaN, too few nodes, zero cell size) is refused the same way.
#pragma once

#include <stdexcept>
#include <string>

#include "terrain/height_grid.h"
#include "terrain/memory_budget.h"

namespace bt::terrain {

class GridFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ESRI ASCII grid: header lines `ncols`, `nrows`, `xllcorner|xllcenter`,
// `yllcorner|yllcenter`, `cellsize` (or `dx` and `dy`), optional `nodata_value`, then
// nrows rows of ncols heights, the first row northmost (largest y). Values are taken
// at the cell centres (xllcorner + cellsize/2, ...), as ESRI defines them. NODATA
// cells are refused: a contact surface must be complete. ncols x nrows is checked against
// the memory budget (kGridBytesPerNode per node) and the int node index before any data
// is read.
HeightGrid load_esri_ascii(const std::string& path,
                           const MemoryBudget& budget = MemoryBudget::physical());
// The same from the file's text; file_name stands in for the path in errors.
HeightGrid parse_esri_ascii(const std::string& file_text, const std::string& file_name,
                            const MemoryBudget& budget = MemoryBudget::physical());

// CSV grid: one row of comma-separated heights (m) per line; row k lies at
// y = y0_m + k dy_m, column i at x = x0_m + i dx_m. Blank lines and lines starting
// with '#' are skipped. Every row must have the same number of values. The first row's
// length times the file's line count is checked against the budget before the values are
// stored.
HeightGrid load_csv_grid(const std::string& path, double x0_m, double y0_m, double dx_m,
                         double dy_m, const MemoryBudget& budget = MemoryBudget::physical());
HeightGrid parse_csv_grid(const std::string& file_text, const std::string& file_name, double x0_m,
                          double y0_m, double dx_m, double dy_m,
                          const MemoryBudget& budget = MemoryBudget::physical());

// Bytes a reader holds per grid node: the heights in file order and in node order.
inline constexpr double kGridBytesPerNode = 2.0 * sizeof(double);

}  // namespace bt::terrain
