// Rasters through GDAL: any single-band raster GDAL opens (GeoTIFF first) read as a
// heightfield, and a grid of cell values written as a GeoTIFF. The ESRI ASCII and CSV
// grids keep their own reader (grid_io.h) for its file:line errors.
//
// Placement: the raster's pixels are cell values, as in an ESRI grid, so node (i, j) of
// the HeightGrid sits at the centre of pixel (i, j) counted from the raster's lower-left
// (south-west) corner, and that corner lands at origin_m in world x, y. Projected
// coordinates (hundreds of km in UTM) thus become small world coordinates. A projected
// CRS in feet is scaled to metres; a raster without a CRS is taken as metres.
//
// Refused (GridFormatError naming the file and the reason): no geotransform, a rotated
// or sheared one, a geographic (degrees) or geocentric CRS, more than kMaxRasterCells
// cells (checked before reading), a missing band, complex values, no-data cells (the
// count and the first one; a rigid surface must be complete), an unknown vertical unit,
// an ESRI ASCII grid (grid_io reads those).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "terrain/grid_io.h"
#include "terrain/height_grid.h"

namespace bt::terrain {

// Cells a raster may have (as the ESRI ASCII reader's node limit: 1.6 GB of heights).
inline constexpr std::int64_t kMaxRasterCells = 200'000'000;

// Where a raster read through GDAL came from, so that an output over the same ground
// can be written in the same CRS: world (x, y) maps to CRS
// (corner_x + (x - origin_x_m) / metres_per_unit, corner_y + (y - origin_y_m) / ...).
struct RasterGeoref {
  std::string crs_wkt;    // the CRS as WKT; empty: none (local metres)
  double corner_x = 0.0;  // the raster's lower-left corner, CRS units
  double corner_y = 0.0;
  double metres_per_unit = 1.0;  // the CRS's linear unit
  double origin_x_m = 0.0;       // world position of that corner (origin_m)
  double origin_y_m = 0.0;
  double crs_x(double x_m) const { return corner_x + (x_m - origin_x_m) / metres_per_unit; }
  double crs_y(double y_m) const { return corner_y + (y_m - origin_y_m) / metres_per_unit; }
};

struct RasterOptions {
  double origin_x_m = 0.0;  // world position of the raster's lower-left corner
  double origin_y_m = 0.0;
  int band = 1;  // 1-based, as GDAL counts
};

struct RasterGrid {
  HeightGrid grid;
  RasterGeoref georef;
};

// Reads band opt.band of the raster at path. Heights are the band's values times its
// scale plus its offset, in the band's unit (empty: metres), converted to metres.
RasterGrid load_gdal_raster(const std::string& path, const RasterOptions& opt = {});

// Metres per vertical unit for a band unit name ("m", "metre", "ft", "foot",
// "US survey foot", ...; case-insensitive; empty is metres), nullopt if unknown.
std::optional<double> metres_per_vertical_unit(std::string_view unit);

// ncols x nrows cells of dx_m x dy_m whose lower-left corner is at (x_ll_m, y_ll_m) in
// world coordinates; values in metres, row-major, first row northmost (as ESRI).
struct CellRaster {
  long ncols = 0, nrows = 0;
  double x_ll_m = 0.0, y_ll_m = 0.0, dx_m = 0.0, dy_m = 0.0;
  std::vector<double> values_north_first;
};

// Writes r as a single-band Float64 GeoTIFF (GTiff driver, unit "m") to "<path>.partial"
// and renames it to path. With georef, in its CRS and coordinates; without, a plain local
// grid in world metres and no CRS. Throws std::runtime_error naming the path.
void write_geotiff(const std::string& path, const CellRaster& r, const RasterGeoref* georef);

}  // namespace bt::terrain
