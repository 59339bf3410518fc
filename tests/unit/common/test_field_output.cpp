// FieldSeriesWriter: the .xdmf indexes exactly the datasets of the .h5 file, for 2 frames.
// Reference: the HDF5 file itself, opened with the HDF5 C API (dataset names and shapes).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "wavestrike/common/field_output.hpp"

namespace {
namespace fs = std::filesystem;
using namespace wavestrike::common;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Shape of a dataset in an HDF5 file, or empty if absent.
std::vector<hsize_t> shape(const std::string& file, const std::string& dataset) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::vector<hsize_t> out;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  if (d >= 0) {
    const hid_t s = H5Dget_space(d);
    const int n = H5Sget_simple_extent_ndims(s);
    out.resize(n);
    H5Sget_simple_extent_dims(s, out.data(), nullptr);
    H5Sclose(s);
    H5Dclose(d);
  }
  H5Fclose(f);
  return out;
}

std::vector<double> read_doubles(const std::string& file, const std::string& dataset, std::size_t n) {
  std::vector<double> v(n);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

TEST(FieldSeriesWriter, XdmfReferencesTheH5DatasetsForTwoFrames) {
  const std::string dir = std::string(WAVESTRIKE_TEST_OUT) + "/fields";
  fs::remove_all(dir);
  fs::create_directories(dir);
  FieldSeriesWriter w(dir, "particles");
  for (int k = 0; k < 2; ++k) {
    FieldFrame f;
    f.time = 0.05 * k;
    f.dim = 2;
    const std::size_t n = 3 + k;  // frames of different sizes
    for (std::size_t i = 0; i < n; ++i) {
      f.points.push_back(i * 0.1);
      f.points.push_back(k + i * 0.01);
    }
    Field vel{"velocity", 2, {}}, pres{"pressure", 1, {}};
    for (std::size_t i = 0; i < n; ++i) {
      vel.values.push_back(1.0 * i);
      vel.values.push_back(-1.0 * i);
      pres.values.push_back(100.0 * i + k);
    }
    f.point_fields = {vel, pres};
    w.write(f);
  }
  EXPECT_EQ(w.frames(), 2);
  EXPECT_EQ(w.h5_path(), dir + "/particles.h5");
  EXPECT_EQ(w.xdmf_path(), dir + "/particles.xdmf");
  ASSERT_TRUE(fs::exists(w.h5_path()));
  ASSERT_TRUE(fs::exists(w.xdmf_path()));
  EXPECT_FALSE(fs::exists(w.xdmf_path() + ".tmp"));

  const std::string xml = slurp(w.xdmf_path());
  EXPECT_NE(xml.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(xml.find("<Time Value=\"0\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Time Value=\"0.05\"/>"), std::string::npos) << xml;
  // Every HDF DataItem: its Dimensions match the dataset's shape in the .h5 file.
  const std::regex item("<DataItem Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):(/[^<]+)</DataItem>");
  std::set<std::string> referenced;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator(); ++it) {
    const std::string dims = (*it)[1], file = (*it)[2], ds = (*it)[3];
    EXPECT_EQ(file, "particles.h5");  // relative to the .xdmf, so the folder can be moved
    const auto s = shape(dir + "/" + file, ds);
    ASSERT_FALSE(s.empty()) << "dataset " << ds << " referenced by the XDMF is not in the file";
    std::string got;
    for (std::size_t q = 0; q < s.size(); ++q) got += (q ? " " : "") + std::to_string(s[q]);
    EXPECT_EQ(dims, got) << ds;
    referenced.insert(ds);
  }
  EXPECT_EQ(referenced, (std::set<std::string>{"/frame_000000/points", "/frame_000000/velocity",
                                               "/frame_000000/pressure", "/frame_000001/points",
                                               "/frame_000001/velocity", "/frame_000001/pressure"}));
  EXPECT_NE(xml.find("NumberOfElements=\"3\""), std::string::npos);
  EXPECT_NE(xml.find("NumberOfElements=\"4\""), std::string::npos);
  // Content: 2D points and vectors padded with z = 0.
  const auto pts = read_doubles(w.h5_path(), "/frame_000001/points", 12);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(pts[3 * i], i * 0.1);
    EXPECT_EQ(pts[3 * i + 1], 1 + i * 0.01);
    EXPECT_EQ(pts[3 * i + 2], 0.0);
  }
  const auto vel = read_doubles(w.h5_path(), "/frame_000001/velocity", 12);
  EXPECT_EQ(vel[3], 1.0);
  EXPECT_EQ(vel[4], -1.0);
  EXPECT_EQ(vel[5], 0.0);
  EXPECT_EQ(read_doubles(w.h5_path(), "/frame_000001/pressure", 4)[3], 301.0);
}

TEST(FieldSeriesWriter, CellTopologyReferencesCells) {
  const std::string dir = std::string(WAVESTRIKE_TEST_OUT) + "/fields_cells";
  fs::remove_all(dir);
  fs::create_directories(dir);
  FieldSeriesWriter w(dir, "mesh");
  FieldFrame f;
  f.dim = 3;
  f.points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  f.topology = "Quadrilateral";
  f.nodes_per_cell = 4;
  f.connectivity = {0, 1, 2, 3};
  f.cell_fields = {Field{"stress", 1, {5.0}}};
  w.write(f);
  const std::string xml = slurp(w.xdmf_path());
  EXPECT_NE(xml.find("TopologyType=\"Quadrilateral\" NumberOfElements=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("mesh.h5:/frame_000000/cells"), std::string::npos) << xml;
  EXPECT_NE(xml.find("mesh.h5:/frame_000000/cell_stress"), std::string::npos) << xml;
  EXPECT_EQ(shape(w.h5_path(), "/frame_000000/cells"), (std::vector<hsize_t>{1, 4}));
  EXPECT_EQ(shape(w.h5_path(), "/frame_000000/cell_stress"), (std::vector<hsize_t>{1}));
}

}  // namespace
