#pragma once
// Restart files: a flat HDF5 file of named datasets (double or int64 arrays) and scalar attributes.
// Writing goes to FILE.tmp and is renamed into place on close, so a restart file on disk is always a
// complete state, never half of one.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace wavestrike::common {

class RestartData {
 public:
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> integers;
  std::map<std::string, std::string> texts;

  void write(const std::string& path) const;  ///< atomic (tmp + rename)
  static RestartData read(const std::string& path);  ///< throws std::runtime_error naming the file

  const std::vector<double>& real_array(const std::string& name) const;
  const std::vector<std::int64_t>& integer_array(const std::string& name) const;
  double real_scalar(const std::string& name) const;
  std::int64_t integer_scalar(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  std::string source;  ///< the file it was read from, for messages
};

}  // namespace wavestrike::common
