// A small writer of VTK XML PolyData (.vtp) and collection (.pvd) files, the formats
// ParaView opens directly (VTK file-format documentation, "XML File Formats").
// Binary: every array goes into one <AppendedData encoding="raw"> block, each prefixed
// by its byte count as UInt64 (header_type="UInt64"), little-endian, so a step of a
// 1.1M-element net is written with a few large fwrite calls straight from the caller's
// buffers. Files are written as "<path>.partial" and renamed when complete.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/outputs.h"

namespace bt::engine::vtk {

// The element type of a data array, as the VTK XML "type" attribute names it.
enum class ScalarType : std::uint8_t { float32, float64, int32, uint8 };

// A named array of `tuples` x `components` values of `type` (not owned).
struct Array {
  std::string name;
  ScalarType type = ScalarType::float32;
  int components = 1;
  const void* data = nullptr;
  std::size_t tuples = 0;
};

// Cells of one kind: offsets[c] is one past the last index of cell c in connectivity.
struct Cells {
  const std::int32_t* connectivity = nullptr;
  const std::int32_t* offsets = nullptr;
  std::size_t count = 0;
};

struct PolyData {
  Array points;  // 3 components, Float32 or Float64
  Cells verts, lines, polys;
  std::vector<Array> point_data, cell_data;
};

// Writes path (via path.partial); returns the file's size in bytes. Throws
// std::runtime_error naming the file on I/O errors or inconsistent array sizes.
std::size_t write_polydata(const std::string& path, const PolyData& pd);

// A .pvd collection: one <DataSet timestep part file> per written file. Entries are
// streamed into "<path>.partial"; only commit() closes the XML and renames it, so a
// run that fails leaves no .pvd that claims to be complete.
class PvdWriter {
 public:
  explicit PvdWriter(const std::string& path);
  // file: relative to the .pvd's folder. part: 0, 1, ... one per kind of file.
  void add(double t_s, int part, const std::string& file);
  void commit();
  std::size_t bytes() const { return bytes_; }

 private:
  PartialFile file_;
  std::size_t bytes_ = 0;
};

}  // namespace bt::engine::vtk
