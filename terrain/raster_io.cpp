#include "terrain/raster_io.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <array>
#include <climits>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "terrain/text_io.h"

namespace bt::terrain {
namespace {

void gdal_init() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

// GDAL reports through its error handler; here its messages go into our errors instead
// of to stderr (the handler stack is per thread).
class QuietGdal {
 public:
  QuietGdal() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietGdal() { CPLPopErrorHandler(); }
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
};

std::string gdal_message() {
  const std::string m = CPLGetLastErrorMsg();
  return m.empty() ? std::string() : " (GDAL: " + m + ")";
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw GridFormatError(path + ": " + what);
}

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

// The raster's pixel grid in CRS units, from its geotransform.
struct Placement {
  int ncols = 0, nrows = 0;
  double px_x = 0.0, px_y = 0.0;          // pixel size (> 0), CRS units
  double corner_x = 0.0, corner_y = 0.0;  // lower-left corner, CRS units
  bool columns_west_first = true;
  bool rows_north_first = true;
};

Placement read_placement(GDALDataset& ds, const std::string& path) {
  Placement p;
  p.ncols = ds.GetRasterXSize();
  p.nrows = ds.GetRasterYSize();
  const std::int64_t cells = static_cast<std::int64_t>(p.ncols) * p.nrows;
  if (cells > kMaxRasterCells) {
    fail(path, "raster of " + std::to_string(p.ncols) + " x " + std::to_string(p.nrows) + " = " +
                   std::to_string(cells) +
                   " cells is more than the 200000000 a heightfield may have; crop or "
                   "resample it (gdal_translate -srcwin or -tr)");
  }
  std::array<double, 6> gt{};
  if (ds.GetGeoTransform(gt.data()) != CE_None) {
    fail(path, "the raster has no geotransform, so its cell size and position are unknown");
  }
  for (double v : gt) {
    if (!std::isfinite(v)) fail(path, "the raster's geotransform is not finite");
  }
  if (gt[2] != 0.0 || gt[4] != 0.0) {
    fail(path, "the raster is rotated or sheared (geotransform rotation terms " + num(gt[2]) +
                   ", " + num(gt[4]) +
                   "); warp it north-up first (gdalwarp) so its rows and columns follow x and y");
  }
  if (gt[1] == 0.0 || gt[5] == 0.0) fail(path, "the raster's pixel size is zero");
  p.px_x = std::abs(gt[1]);
  p.px_y = std::abs(gt[5]);
  p.columns_west_first = gt[1] > 0.0;
  p.rows_north_first = gt[5] < 0.0;  // north-up: negative dy, first row northmost
  p.corner_x = std::min(gt[0], gt[0] + gt[1] * p.ncols);
  p.corner_y = std::min(gt[3], gt[3] + gt[5] * p.nrows);
  return p;
}

// Metres per horizontal CRS unit; refuses CRSs whose axes are not lengths in a plane.
double crs_metres_per_unit(GDALDataset& ds, const std::string& path, std::string& wkt) {
  const OGRSpatialReference* srs = ds.GetSpatialRef();
  if (!srs || srs->IsEmpty()) return 1.0;  // no CRS: local coordinates in metres
  const char* name = srs->GetName() ? srs->GetName() : "unnamed";
  if (srs->IsGeographic()) {
    fail(path, std::string("the raster's CRS \"") + name +
                   "\" is geographic (degrees); reproject it to a projected CRS in metres "
                   "(e.g. its UTM zone: gdalwarp -t_srs EPSG:326NN)");
  }
  if (!srs->IsProjected() && !srs->IsLocal()) {
    fail(path, std::string("the raster's CRS \"") + name +
                   "\" is neither projected nor local; reproject it to a projected CRS in metres");
  }
  const double unit_m = srs->GetLinearUnits(static_cast<const char**>(nullptr));
  if (!(unit_m > 0.0) || !std::isfinite(unit_m)) {
    fail(path, std::string("the raster's CRS \"") + name + "\" has no usable linear unit");
  }
  char* text = nullptr;
  if (srs->exportToWkt(&text) == OGRERR_NONE && text) wkt = text;
  CPLFree(text);
  return unit_m;
}

// Refuses no-data (masked) and non-finite cells: the count and the first one, with the
// raster's pixel/line (0-based from the top-left, as gdalinfo counts) and world x, y.
void check_complete(GDALRasterBand& band, const std::vector<double>& raw, const Placement& p,
                    const std::string& path, const RasterOptions& opt, double unit_m) {
  std::vector<unsigned char> mask;
  if (!(band.GetMaskFlags() & GMF_ALL_VALID)) {
    mask.resize(raw.size());
    if (band.GetMaskBand()->RasterIO(GF_Read, 0, 0, p.ncols, p.nrows, mask.data(), p.ncols, p.nrows,
                                     GDT_Byte, 0, 0, nullptr) != CE_None) {
      fail(path, "cannot read the raster's no-data mask" + gdal_message());
    }
  }
  std::size_t bad = 0, first = 0;
  for (std::size_t k = 0; k < raw.size(); ++k) {
    if ((!mask.empty() && mask[k] == 0) || !std::isfinite(raw[k])) {
      if (bad++ == 0) first = k;
    }
  }
  if (bad == 0) return;
  const std::size_t nc = static_cast<std::size_t>(p.ncols);
  const long pixel = static_cast<long>(first % nc), line = static_cast<long>(first / nc);
  const long i = p.columns_west_first ? pixel : p.ncols - 1 - pixel;
  const long j = p.rows_north_first ? p.nrows - 1 - line : line;
  const double x = opt.origin_x_m + (static_cast<double>(i) + 0.5) * p.px_x * unit_m;
  const double y = opt.origin_y_m + (static_cast<double>(j) + 0.5) * p.px_y * unit_m;
  fail(path, std::to_string(bad) + " no-data cell" + (bad == 1 ? "" : "s") +
                 " (the first at pixel " + std::to_string(pixel) + ", line " +
                 std::to_string(line) + ", world x = " + num(x) + " m, y = " + num(y) +
                 " m); a heightfield must be complete: fill the holes first (gdal_fillnodata)");
}

GDALRasterBand& open_band(GDALDataset& ds, const std::string& path, int band_no) {
  const int bands = ds.GetRasterCount();
  if (band_no < 1 || band_no > bands) {
    fail(path, "band " + std::to_string(band_no) + " asked for, the raster has " +
                   std::to_string(bands) + " band" + (bands == 1 ? "" : "s"));
  }
  GDALRasterBand& band = *ds.GetRasterBand(band_no);
  if (GDALDataTypeIsComplex(band.GetRasterDataType())) {
    fail(path, "band " + std::to_string(band_no) + " holds complex numbers, not heights");
  }
  return band;
}

// Metres per unit of the band's values, refusing a unit not known here.
double band_metres_per_unit(GDALRasterBand& band, const std::string& path) {
  const char* u = band.GetUnitType();
  const std::string unit = u ? u : "";
  const std::optional<double> m = metres_per_vertical_unit(unit);
  if (!m) {
    fail(path, "unknown vertical unit \"" + unit +
                   "\" of the band's heights; known: m (metre, meter), cm, mm, ft (foot, "
                   "feet), US survey foot (ftUS)");
  }
  return *m;
}

}  // namespace

std::optional<double> metres_per_vertical_unit(std::string_view unit) {
  const std::string u = text::lower(text::trim(unit));
  if (u.empty() || u == "m" || u == "metre" || u == "meter" || u == "metres" || u == "meters") {
    return 1.0;
  }
  if (u == "cm" || u == "centimetre" || u == "centimeter") return 0.01;
  if (u == "mm" || u == "millimetre" || u == "millimeter") return 0.001;
  if (u == "ft" || u == "foot" || u == "feet" || u == "international foot") return 0.3048;
  if (u == "us survey foot" || u == "us survey feet" || u == "ftus" || u == "us-ft" ||
      u == "us_survey_foot") {
    return 1200.0 / 3937.0;
  }
  return std::nullopt;
}

RasterGrid load_gdal_raster(const std::string& path, const RasterOptions& opt) {
  gdal_init();
  const QuietGdal quiet;
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) fail(path, "cannot open as a raster" + gdal_message());
  // One reader per format: ESRI ASCII grids go through grid_io (file:line errors, header
  // placement), never through GDAL's own ASCII driver.
  if (std::string(ds->GetDriver()->GetDescription()) == "AAIGrid") {
    fail(path,
         "is an ESRI ASCII grid: name it .asc (or set format = \"asc\") so the project's own "
         "reader places it by its header");
  }
  const Placement p = read_placement(*ds, path);
  RasterGeoref geo;
  geo.metres_per_unit = crs_metres_per_unit(*ds, path, geo.crs_wkt);
  geo.corner_x = p.corner_x;
  geo.corner_y = p.corner_y;
  geo.origin_x_m = opt.origin_x_m;
  geo.origin_y_m = opt.origin_y_m;
  GDALRasterBand& band = open_band(*ds, path, opt.band);
  const double vertical_m = band_metres_per_unit(band, path);

  std::vector<double> raw(static_cast<std::size_t>(p.ncols) * static_cast<std::size_t>(p.nrows));
  if (band.RasterIO(GF_Read, 0, 0, p.ncols, p.nrows, raw.data(), p.ncols, p.nrows, GDT_Float64, 0,
                    0, nullptr) != CE_None) {
    fail(path, "cannot read band " + std::to_string(opt.band) + gdal_message());
  }
  check_complete(band, raw, p, path, opt, geo.metres_per_unit);
  const double scale = band.GetScale(), offset = band.GetOffset();

  // Node (i, j), j = 0 southmost, as the ESRI ASCII reader orders them.
  const std::size_t nc = static_cast<std::size_t>(p.ncols), nr = static_cast<std::size_t>(p.nrows);
  std::vector<double> h(raw.size());
  for (std::size_t j = 0; j < nr; ++j) {
    const std::size_t line = p.rows_north_first ? nr - 1 - j : j;
    for (std::size_t i = 0; i < nc; ++i) {
      const std::size_t pixel = p.columns_west_first ? i : nc - 1 - i;
      h[i + nc * j] = (raw[pixel + nc * line] * scale + offset) * vertical_m;
    }
  }
  const double dx_m = p.px_x * geo.metres_per_unit, dy_m = p.px_y * geo.metres_per_unit;
  try {
    HeightGrid g(p.ncols, p.nrows, opt.origin_x_m + 0.5 * dx_m, opt.origin_y_m + 0.5 * dy_m, dx_m,
                 dy_m, std::move(h));
    return RasterGrid{std::move(g), std::move(geo)};
  } catch (const std::invalid_argument& e) {
    fail(path, e.what());
  }
}

void write_geotiff(const std::string& path, const CellRaster& r, const RasterGeoref* georef) {
  if (r.ncols < 1 || r.nrows < 1 || r.ncols > INT_MAX || r.nrows > INT_MAX ||
      r.values_north_first.size() !=
          static_cast<std::size_t>(r.ncols) * static_cast<std::size_t>(r.nrows)) {
    throw std::runtime_error(path + ": raster size does not match its values");
  }
  gdal_init();
  const QuietGdal quiet;
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!drv) throw std::runtime_error(path + ": GDAL has no GTiff driver");
  const std::string partial = path + ".partial";
  const auto failed = [&](const std::string& what) {
    std::error_code ec;
    std::filesystem::remove(partial, ec);
    throw std::runtime_error(path + ": " + what + gdal_message());
  };
  const int nc = static_cast<int>(r.ncols), nr = static_cast<int>(r.nrows);
  {
    char** opts = CSLSetNameValue(nullptr, "COMPRESS", "DEFLATE");
    opts = CSLSetNameValue(opts, "PREDICTOR", "3");  // floating-point predictor
    GDALDatasetUniquePtr ds(drv->Create(partial.c_str(), nc, nr, 1, GDT_Float64, opts));
    CSLDestroy(opts);
    if (!ds) failed("cannot create " + partial);
    const double unit = georef ? georef->metres_per_unit : 1.0;
    const double y_top_m = r.y_ll_m + r.dy_m * static_cast<double>(r.nrows);
    std::array<double, 6> gt{
        georef ? georef->crs_x(r.x_ll_m) : r.x_ll_m, r.dx_m / unit, 0.0,
        georef ? georef->crs_y(y_top_m) : y_top_m,   0.0,           -r.dy_m / unit};
    if (ds->SetGeoTransform(gt.data()) != CE_None) failed("cannot set the geotransform");
    if (georef && !georef->crs_wkt.empty() &&
        ds->SetProjection(georef->crs_wkt.c_str()) != CE_None) {
      failed("cannot set the CRS");
    }
    GDALRasterBand* band = ds->GetRasterBand(1);
    band->SetUnitType("m");
    std::vector<double> v = r.values_north_first;  // RasterIO takes a non-const buffer
    if (band->RasterIO(GF_Write, 0, 0, nc, nr, v.data(), nc, nr, GDT_Float64, 0, 0, nullptr) !=
        CE_None) {
      failed("cannot write the heights");
    }
    ds.reset();  // closes (flushes) the file
    if (CPLGetLastErrorType() == CE_Failure) failed("write failed");
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) failed("cannot rename " + partial + " into place");
}

}  // namespace bt::terrain
