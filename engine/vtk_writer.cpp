#include "engine/vtk_writer.h"

#include <bit>
#include <filesystem>
#include <stdexcept>

namespace bt::engine::vtk {

static_assert(std::endian::native == std::endian::little,
              "the VTK writer declares byte_order=\"LittleEndian\"");

namespace {

const char* type_name(ScalarType t) {
  switch (t) {
    case ScalarType::float32:
      return "Float32";
    case ScalarType::float64:
      return "Float64";
    case ScalarType::int32:
      return "Int32";
    case ScalarType::uint8:
      return "UInt8";
  }
  return "?";
}

std::size_t type_size(ScalarType t) {
  switch (t) {
    case ScalarType::float32:
    case ScalarType::int32:
      return 4;
    case ScalarType::float64:
      return 8;
    case ScalarType::uint8:
      return 1;
  }
  return 0;
}

// One block of the appended section.
struct Block {
  const void* data;
  std::uint64_t bytes;
};

class Layout {
 public:
  // Declares an array in the XML and reserves its block; returns the XML element.
  std::string array(const std::string& name, ScalarType type, int components, const void* data,
                    std::size_t values) {
    const std::uint64_t bytes = static_cast<std::uint64_t>(values) * type_size(type);
    std::string x = "<DataArray type=\"";
    x += type_name(type);
    x += '"';
    if (!name.empty()) x += " Name=\"" + name + "\"";
    if (components != 1) x += " NumberOfComponents=\"" + std::to_string(components) + "\"";
    x += " format=\"appended\" offset=\"" + std::to_string(offset_) + "\"/>\n";
    blocks_.push_back({data, bytes});
    offset_ += sizeof(std::uint64_t) + bytes;
    return x;
  }
  const std::vector<Block>& blocks() const { return blocks_; }

 private:
  std::uint64_t offset_ = 0;
  std::vector<Block> blocks_;
};

void check(const Array& a, std::size_t tuples, const std::string& path) {
  if (a.tuples != tuples || (a.data == nullptr && tuples > 0) || a.components < 1) {
    throw std::runtime_error(path + ": array '" + a.name + "' has " + std::to_string(a.tuples) +
                             " tuples, expected " + std::to_string(tuples));
  }
}

}  // namespace

std::size_t write_polydata(const std::string& path, const PolyData& pd) {
  const std::size_t np = pd.points.tuples;
  if (pd.points.components != 3 ||
      (pd.points.type != ScalarType::float32 && pd.points.type != ScalarType::float64)) {
    throw std::runtime_error(path + ": points must be 3-component Float32 or Float64");
  }
  for (const Array& a : pd.point_data) check(a, np, path);
  const std::size_t nc = pd.verts.count + pd.lines.count + pd.polys.count;
  for (const Array& a : pd.cell_data) check(a, nc, path);

  Layout L;
  std::string x;
  x.reserve(4096);
  x += "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n<PolyData>\n";
  x += "<Piece NumberOfPoints=\"" + std::to_string(np) + "\" NumberOfVerts=\"" +
       std::to_string(pd.verts.count) + "\" NumberOfLines=\"" + std::to_string(pd.lines.count) +
       "\" NumberOfStrips=\"0\" NumberOfPolys=\"" + std::to_string(pd.polys.count) + "\">\n";
  x += "<PointData>\n";
  for (const Array& a : pd.point_data)
    x += L.array(a.name, a.type, a.components, a.data, a.tuples * a.components);
  x += "</PointData>\n<CellData>\n";
  for (const Array& a : pd.cell_data)
    x += L.array(a.name, a.type, a.components, a.data, a.tuples * a.components);
  x += "</CellData>\n<Points>\n";
  x += L.array("Points", pd.points.type, 3, pd.points.data, 3 * np);
  x += "</Points>\n";
  const std::pair<const char*, const Cells*> kinds[] = {
      {"Verts", &pd.verts}, {"Lines", &pd.lines}, {"Polys", &pd.polys}};
  for (const auto& [tag, c] : kinds) {
    x += std::string("<") + tag + ">\n";
    const std::size_t n_conn =
        c->count > 0 ? static_cast<std::size_t>(c->offsets[c->count - 1]) : 0;
    x += L.array("connectivity", ScalarType::int32, 1, c->connectivity, n_conn);
    x += L.array("offsets", ScalarType::int32, 1, c->offsets, c->count);
    x += std::string("</") + tag + ">\n";
  }
  x += "</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";

  // Small pieces are gathered in one buffer (kept between calls) and large arrays
  // written straight from the caller's memory: a few system calls per file, no copy
  // of a big net's arrays.
  constexpr std::uint64_t kDirect = 1 << 16;
  thread_local std::string buf;
  buf.assign(x);
  PartialFile f(path);
  std::size_t total = 0;
  auto flush = [&]() {
    f.write(buf.data(), buf.size());
    total += buf.size();
    buf.clear();
  };
  for (const Block& b : L.blocks()) {
    buf.append(reinterpret_cast<const char*>(&b.bytes), sizeof b.bytes);
    if (b.bytes < kDirect) {
      buf.append(static_cast<const char*>(b.data), static_cast<std::size_t>(b.bytes));
    } else {
      flush();
      f.write(b.data, static_cast<std::size_t>(b.bytes));
      total += static_cast<std::size_t>(b.bytes);
    }
  }
  buf += "\n</AppendedData>\n</VTKFile>\n";
  flush();
  f.commit();
  return total;
}

PvdWriter::PvdWriter(const std::string& path) : file_(path) {
  const std::string head =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "<Collection>\n";
  file_.write(head);
  bytes_ += head.size();
}

void PvdWriter::add(double t_s, int part, const std::string& file) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", t_s);
  const std::string line = std::string("<DataSet timestep=\"") + buf + "\" group=\"\" part=\"" +
                           std::to_string(part) + "\" file=\"" + file + "\"/>\n";
  file_.write(line);
  bytes_ += line.size();
}

void PvdWriter::commit() {
  const std::string tail = "</Collection>\n</VTKFile>\n";
  file_.write(tail);
  bytes_ += tail.size();
  file_.commit();
}

}  // namespace bt::engine::vtk
