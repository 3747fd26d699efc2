// The scenario keys of a raster read through GDAL (terrain/raster_io.h), shared by
// [ground] type = "heightfield" (and its scene shape) and [soil] surface:
//   origin_m = [x, y]  world position (m) of the raster's lower-left corner, [0, 0]
//   band = 1           the band that holds the heights
// ESRI ASCII and CSV grids keep the project's own readers; the format follows the file's
// extension (.asc, .csv; anything else goes to GDAL).
#pragma once

#include <string>

#include "engine/scenario_reader.h"
#include "terrain/raster_io.h"

namespace bt::engine {

// "asc", "csv" or "gdal" by the file's extension (case-insensitive).
std::string grid_format_of(const std::string& file);

// Reads origin_m and band, then the raster at path; its errors (naming the file) are
// reported under file_key.
terrain::RasterGrid load_raster(SectionReader& r, const std::string& file_key,
                                const std::string& path);

// Refuses band, which applies to GDAL rasters only (origin_m is the caller's: CSV grids
// take it as their first node).
void refuse_band(SectionReader& r, const std::string& format);

}  // namespace bt::engine
