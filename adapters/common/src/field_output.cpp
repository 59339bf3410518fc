#include "wavestrike/common/field_output.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "hdf5_util.hpp"
#include "wavestrike/common/run_output.hpp"

namespace wavestrike::common {

FieldSeriesWriter::FieldSeriesWriter(std::string dir, std::string name)
    : dir_(std::move(dir)), name_(std::move(name)) {}

std::string FieldSeriesWriter::h5_path() const { return dir_ + "/" + name_ + ".h5"; }
std::string FieldSeriesWriter::xdmf_path() const { return dir_ + "/" + name_ + ".xdmf"; }

void FieldSeriesWriter::write(const FieldFrame& f) {
  if (f.dim < 1 || f.dim > 3) throw std::invalid_argument("FieldSeriesWriter: dim must be 1..3");
  const std::size_t n = f.points.size() / static_cast<std::size_t>(f.dim);
  const std::size_t n_cells = f.connectivity.empty() ? 0 : f.connectivity.size() / f.nodes_per_cell;

  const bool first = times_.empty();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t fid = first ? H5Fcreate(h5_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)
                    : H5Fopen(h5_path().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  h5::Handle file(fid, H5Fclose, "open " + h5_path());
  std::ostringstream gname;
  gname << "frame_" << std::setw(6) << std::setfill('0') << times_.size();
  h5::Handle group(H5Gcreate2(file, gname.str().c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                   "create group " + gname.str());

  std::vector<double> xyz(n * 3, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < f.dim; ++d) xyz[3 * i + d] = f.points[f.dim * i + d];
  h5::write_dataset(group, "points", xyz.data(), n, 3);
  FrameInfo info{n, n_cells, f.topology, f.nodes_per_cell, {}, {}};
  if (n_cells > 0) h5::write_dataset(group, "cells", f.connectivity.data(), n_cells, f.nodes_per_cell);
  for (const Field& fld : f.point_fields) {
    // 2D vectors are padded to 3 components so ParaView shows them as vectors.
    if (fld.components == f.dim && f.dim < 3 && fld.components > 1) {
      std::vector<double> pad(n * 3, 0.0);
      for (std::size_t i = 0; i < n; ++i)
        for (int d = 0; d < f.dim; ++d) pad[3 * i + d] = fld.values[f.dim * i + d];
      h5::write_dataset(group, fld.name, pad.data(), n, 3);
      info.point_fields.push_back({fld.name, 3});
    } else {
      h5::write_dataset(group, fld.name, fld.values.data(), n, fld.components);
      info.point_fields.push_back({fld.name, fld.components});
    }
  }
  for (const Field& fld : f.cell_fields) {
    h5::write_dataset(group, "cell_" + fld.name, fld.values.data(), n_cells, fld.components);
    info.cell_fields.push_back({fld.name, fld.components});
  }
  times_.push_back(f.time);
  info_.push_back(info);
  write_xdmf();
}

void FieldSeriesWriter::write_xdmf() const {
  std::ostringstream x;
  const std::string h5 = name_ + ".h5";
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
    << "<Grid Name=\"" << name_ << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  x << std::setprecision(12);
  for (std::size_t k = 0; k < times_.size(); ++k) {
    const FrameInfo& fi = info_[k];
    std::ostringstream g;
    g << "frame_" << std::setw(6) << std::setfill('0') << k;
    x << "<Grid Name=\"" << g.str() << "\" GridType=\"Uniform\">\n<Time Value=\"" << times_[k] << "\"/>\n";
    if (fi.n_cells == 0) {
      x << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << fi.n_points
        << "\" NodesPerElement=\"1\"/>\n";
    } else {
      x << "<Topology TopologyType=\"" << fi.topology << "\" NumberOfElements=\"" << fi.n_cells << "\"";
      if (fi.topology == "Polyline") x << " NodesPerElement=\"" << fi.nodes_per_cell << "\"";
      x << ">\n<DataItem Dimensions=\"" << fi.n_cells << " " << fi.nodes_per_cell
        << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << h5 << ":/" << g.str()
        << "/cells</DataItem>\n</Topology>\n";
    }
    x << "<Geometry GeometryType=\"XYZ\">\n<DataItem Dimensions=\"" << fi.n_points
      << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":/" << g.str()
      << "/points</DataItem>\n</Geometry>\n";
    auto attr = [&](const std::pair<std::string, int>& p, const char* center, std::size_t count,
                    const std::string& ds) {
      x << "<Attribute Name=\"" << p.first << "\" AttributeType=\"" << (p.second == 1 ? "Scalar" : "Vector")
        << "\" Center=\"" << center << "\">\n<DataItem Dimensions=\"" << count;
      if (p.second > 1) x << " " << p.second;
      x << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":/" << g.str() << "/" << ds
        << "</DataItem>\n</Attribute>\n";
    };
    for (const auto& p : fi.point_fields) attr(p, "Node", fi.n_points, p.first);
    for (const auto& p : fi.cell_fields) attr(p, "Cell", fi.n_cells, "cell_" + p.first);
    x << "</Grid>\n";
  }
  x << "</Grid>\n</Domain>\n</Xdmf>\n";
  write_text_atomic(xdmf_path(), x.str());
}

}  // namespace wavestrike::common
