#pragma once
// Field output for ParaView: one HDF5 file holding a series of frames plus an XDMF file that indexes
// them as a temporal collection. The XDMF is rewritten after every frame and the HDF5 file is closed
// after every frame, so a run that stops mid-way leaves a readable series of its good frames.

#include <cstdint>
#include <string>
#include <vector>

namespace wavestrike::common {

/// One named field on points or cells: `components` values per entry (1 scalar, 3 vector).
struct Field {
  std::string name;
  int components = 1;
  std::vector<double> values;  ///< size = entries * components
};

/// One frame: point coordinates (always stored as 3 components; 2D fills z = 0) and optional cells.
struct FieldFrame {
  double time = 0.0;
  int dim = 3;
  std::vector<double> points;  ///< n_points * dim
  /// XDMF topology: "Polyvertex" (particles), "Quadrilateral", "Polyline", "Triangle", "Hexahedron".
  std::string topology = "Polyvertex";
  int nodes_per_cell = 1;
  std::vector<std::int64_t> connectivity;  ///< n_cells * nodes_per_cell; empty for Polyvertex
  std::vector<Field> point_fields;
  std::vector<Field> cell_fields;
};

class FieldSeriesWriter {
 public:
  /// Writes DIR/NAME.h5 and DIR/NAME.xdmf (created on the first frame; earlier content replaced).
  FieldSeriesWriter(std::string dir, std::string name);
  void write(const FieldFrame& frame);
  int frames() const { return static_cast<int>(times_.size()); }
  std::string h5_path() const;
  std::string xdmf_path() const;

 private:
  void write_xdmf() const;
  struct FrameInfo {
    std::size_t n_points, n_cells;
    std::string topology;
    int nodes_per_cell;
    std::vector<std::pair<std::string, int>> point_fields, cell_fields;
  };
  std::string dir_, name_;
  std::vector<double> times_;
  std::vector<FrameInfo> info_;
};

}  // namespace wavestrike::common
