#include "wavestrike/common/restart_file.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "hdf5_util.hpp"

namespace wavestrike::common {

void RestartData::write(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  {
    h5::Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create " + tmp);
    for (const auto& [name, v] : reals) h5::write_dataset(file, name, v.data(), v.size(), 1);
    for (const auto& [name, v] : integers) h5::write_dataset(file, "i_" + name, v.data(), v.size(), 1);
    for (const auto& [name, s] : texts) {
      std::vector<std::int64_t> bytes(s.begin(), s.end());
      h5::write_dataset(file, "s_" + name, bytes.data(), bytes.size(), 1);
    }
  }
  std::filesystem::rename(tmp, path);
}

namespace {
struct Lister {
  std::vector<std::string> names;
};
herr_t list_cb(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<Lister*>(data)->names.emplace_back(name);
  return 0;
}
}  // namespace

RestartData RestartData::read(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": restart file not found");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t fid = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (fid < 0) throw std::runtime_error(path + ": not a readable HDF5 restart file");
  h5::Handle file(fid, H5Fclose, "open " + path);
  Lister lister;
  H5Literate(file, H5_INDEX_NAME, H5_ITER_INC, nullptr, list_cb, &lister);
  RestartData out;
  out.source = path;
  for (const std::string& name : lister.names) {
    h5::Handle set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
    h5::Handle space(H5Dget_space(set), H5Sclose, "space of " + name);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    h5::Handle type(H5Dget_type(set), H5Tclose, "type of " + name);
    if (H5Tget_class(type) == H5T_FLOAT) {
      std::vector<double> v(n);
      if (n > 0) H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      out.reals[name] = std::move(v);
    } else {
      std::vector<std::int64_t> v(n);
      if (n > 0) H5Dread(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      if (name.rfind("s_", 0) == 0)
        out.texts[name.substr(2)] = std::string(v.begin(), v.end());
      else
        out.integers[name.substr(2)] = std::move(v);
    }
  }
  return out;
}

const std::vector<double>& RestartData::real_array(const std::string& name) const {
  auto it = reals.find(name);
  if (it == reals.end()) throw std::runtime_error(source + ": restart file has no dataset '" + name + "'");
  return it->second;
}
const std::vector<std::int64_t>& RestartData::integer_array(const std::string& name) const {
  auto it = integers.find(name);
  if (it == integers.end()) throw std::runtime_error(source + ": restart file has no dataset '" + name + "'");
  return it->second;
}
double RestartData::real_scalar(const std::string& name) const {
  const auto& v = real_array(name);
  if (v.size() != 1) throw std::runtime_error(source + ": '" + name + "' is not a scalar");
  return v[0];
}
std::int64_t RestartData::integer_scalar(const std::string& name) const {
  const auto& v = integer_array(name);
  if (v.size() != 1) throw std::runtime_error(source + ": '" + name + "' is not a scalar");
  return v[0];
}
const std::string& RestartData::text(const std::string& name) const {
  auto it = texts.find(name);
  if (it == texts.end()) throw std::runtime_error(source + ": restart file has no text '" + name + "'");
  return it->second;
}

}  // namespace wavestrike::common
