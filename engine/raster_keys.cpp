#include "engine/raster_keys.h"

#include <filesystem>
#include <stdexcept>

#include "terrain/text_io.h"

namespace bt::engine {

std::string grid_format_of(const std::string& file) {
  const std::string ext = text::lower(std::filesystem::path(file).extension().string());
  if (ext == ".asc") return "asc";
  if (ext == ".csv") return "csv";
  return "gdal";
}

terrain::RasterGrid load_raster(SectionReader& r, const std::string& file_key,
                                const std::string& path) {
  const std::vector<double> o = r.numbers("origin_m", {0.0, 0.0}, 2);
  terrain::RasterOptions opt;
  opt.origin_x_m = o[0];
  opt.origin_y_m = o[1];
  opt.band = static_cast<int>(r.integer("band", 1, 1, 1 << 20));
  try {
    return terrain::load_gdal_raster(path, opt);
  } catch (const terrain::GridFormatError& e) {
    r.fail(file_key, e.what());
  } catch (const std::invalid_argument& e) {
    r.fail(file_key, e.what());
  }
}

void refuse_band(SectionReader& r, const std::string& format) {
  if (r.has("band")) {
    r.fail("band", "applies to rasters read through GDAL, not to an " + format + " grid");
  }
}

}  // namespace bt::engine
