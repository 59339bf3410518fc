#pragma once
// Small RAII helpers over the HDF5 C API, private to the common library.
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace wavestrike::common::h5 {

class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5: " + what + " failed");
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

inline void write_dataset(hid_t loc, const std::string& name, const double* data, std::size_t rows,
                          std::size_t cols) {
  hsize_t dims[2] = {rows, cols};
  Handle space(H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr), H5Sclose, "dataspace " + name);
  Handle set(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "create dataset " + name);
  if (rows * cols > 0 && H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw std::runtime_error("HDF5: write " + name + " failed");
}

inline void write_dataset(hid_t loc, const std::string& name, const std::int64_t* data, std::size_t rows,
                          std::size_t cols) {
  hsize_t dims[2] = {rows, cols};
  Handle space(H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr), H5Sclose, "dataspace " + name);
  Handle set(H5Dcreate2(loc, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "create dataset " + name);
  if (rows * cols > 0 && H5Dwrite(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw std::runtime_error("HDF5: write " + name + " failed");
}

}  // namespace wavestrike::common::h5
