// Rasters the tests write and read with GDAL itself, independently of terrain/raster_io:
// a GeoTIFF with a chosen CRS, geotransform, no-data value and unit, and the read-back
// of a single-band raster. Test targets that include this link GDAL::GDAL.
#pragma once

#include <cpl_conv.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace bt::test {

struct TiffSpec {
  int ncols = 0, nrows = 0;
  std::vector<double> values;  // row-major, first row = the raster's first line
  std::optional<std::array<double, 6>> geotransform;
  int epsg = 0;  // 0: no CRS
  std::optional<double> nodata;
  std::string unit;  // the band's unit type ("" : none)
  double scale = 1.0, offset = 0.0;
  GDALDataType type = GDT_Float64;
};

inline void write_tiff(const std::string& path, const TiffSpec& s) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDatasetUniquePtr ds(drv->Create(path.c_str(), s.ncols, s.nrows, 1, s.type, nullptr));
  if (!ds) throw std::runtime_error("cannot create " + path);
  if (s.geotransform) {
    std::array<double, 6> gt = *s.geotransform;
    ds->SetGeoTransform(gt.data());
  }
  if (s.epsg != 0) {
    OGRSpatialReference srs;
    srs.importFromEPSG(s.epsg);
    ds->SetSpatialRef(&srs);
  }
  GDALRasterBand* b = ds->GetRasterBand(1);
  if (s.nodata) b->SetNoDataValue(*s.nodata);
  if (!s.unit.empty()) b->SetUnitType(s.unit.c_str());
  if (s.scale != 1.0) b->SetScale(s.scale);
  if (s.offset != 0.0) b->SetOffset(s.offset);
  std::vector<double> v = s.values;
  if (b->RasterIO(GF_Write, 0, 0, s.ncols, s.nrows, v.data(), s.ncols, s.nrows, GDT_Float64, 0, 0,
                  nullptr) != CE_None) {
    throw std::runtime_error("cannot write " + path);
  }
}

// What GDAL itself reads from a single-band raster.
struct TiffRead {
  int ncols = 0, nrows = 0;
  std::array<double, 6> geotransform{};
  bool has_geotransform = false;
  std::string crs_wkt;
  int epsg = 0;
  std::string unit;
  std::vector<double> values;  // first line first
};

inline TiffRead read_tiff(const std::string& path) {
  GDALAllRegister();
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) throw std::runtime_error("GDAL cannot open " + path);
  TiffRead r;
  r.ncols = ds->GetRasterXSize();
  r.nrows = ds->GetRasterYSize();
  r.has_geotransform = ds->GetGeoTransform(r.geotransform.data()) == CE_None;
  if (const OGRSpatialReference* srs = ds->GetSpatialRef()) {
    char* t = nullptr;
    srs->exportToWkt(&t);
    r.crs_wkt = t ? t : "";
    CPLFree(t);
    const char* code = srs->GetAuthorityCode(nullptr);
    if (code) r.epsg = std::stoi(code);
  }
  GDALRasterBand* b = ds->GetRasterBand(1);
  r.unit = b->GetUnitType();
  r.values.resize(static_cast<std::size_t>(r.ncols) * static_cast<std::size_t>(r.nrows));
  if (b->RasterIO(GF_Read, 0, 0, r.ncols, r.nrows, r.values.data(), r.ncols, r.nrows, GDT_Float64,
                  0, 0, nullptr) != CE_None) {
    throw std::runtime_error("GDAL cannot read " + path);
  }
  return r;
}

}  // namespace bt::test
