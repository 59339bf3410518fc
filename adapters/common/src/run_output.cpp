#include "wavestrike/common/run_output.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wavestrike::common {

void make_output_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::runtime_error(dir + ": cannot create the output folder: " + ec.message());
}

void write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot write");
    out << text;
    if (!out) throw std::runtime_error(tmp + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

HistoryWriter::HistoryWriter(const std::string& path, std::vector<Column> columns, bool append)
    : columns_(std::move(columns)), path_(path) {
  const bool exists = append && std::filesystem::exists(path);
  file_ = std::fopen(path.c_str(), exists ? "a" : "w");
  if (!file_) throw std::runtime_error(path + ": cannot write history");
  if (!exists) {
    for (std::size_t i = 0; i < columns_.size(); ++i)
      std::fprintf(file_, "%s%s [%s]", i ? "," : "", columns_[i].name.c_str(), columns_[i].unit.c_str());
    std::fprintf(file_, "\n");
    std::fflush(file_);
  }
}

HistoryWriter::~HistoryWriter() {
  if (file_) std::fclose(file_);
}

HistoryWriter::HistoryWriter(HistoryWriter&& o) noexcept
    : file_(o.file_), columns_(std::move(o.columns_)), path_(std::move(o.path_)) {
  o.file_ = nullptr;
}

HistoryWriter& HistoryWriter::operator=(HistoryWriter&& o) noexcept {
  if (this != &o) {
    if (file_) std::fclose(file_);
    file_ = o.file_;
    columns_ = std::move(o.columns_);
    path_ = std::move(o.path_);
    o.file_ = nullptr;
  }
  return *this;
}

void HistoryWriter::row(const std::vector<double>& values) {
  if (!file_) throw std::logic_error("HistoryWriter: not open");
  if (values.size() != columns_.size())
    throw std::logic_error(path_ + ": history row has " + std::to_string(values.size()) + " values for " +
                           std::to_string(columns_.size()) + " columns");
  for (std::size_t i = 0; i < values.size(); ++i) std::fprintf(file_, "%s%.10g", i ? "," : "", values[i]);
  std::fprintf(file_, "\n");
  std::fflush(file_);
}

std::vector<double> CsvTable::column(const std::string& name) const {
  for (std::size_t c = 0; c < header.size(); ++c) {
    std::string h = header[c];
    const auto sp = h.find(" [");
    if (sp != std::string::npos) h = h.substr(0, sp);
    if (h == name || header[c] == name) {
      std::vector<double> out;
      out.reserve(rows.size());
      for (const auto& r : rows) out.push_back(c < r.size() ? r[c] : NAN);
      return out;
    }
  }
  throw std::runtime_error("CSV has no column '" + name + "'");
}

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  CsvTable t;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    const char sep = line.find(',') != std::string::npos ? ',' : '\t';
    while (std::getline(ss, cell, sep)) {
      while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
      while (!cell.empty() && cell.back() == ' ') cell.pop_back();
      cells.push_back(cell);
    }
    if (t.header.empty()) {
      t.header = cells;
      continue;
    }
    std::vector<double> row;
    for (const auto& c : cells) {
      try {
        row.push_back(std::stod(c));
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": not a number: '" + c + "'");
      }
    }
    t.rows.push_back(std::move(row));
  }
  if (t.header.empty()) throw std::runtime_error(path + ": empty CSV");
  return t;
}

nlohmann::json metrics_to_json(const std::vector<Metric>& metrics) {
  nlohmann::json j = nlohmann::json::object();
  for (const Metric& m : metrics) {
    nlohmann::json e;
    e["value"] = std::isfinite(m.value) ? nlohmann::json(m.value) : nlohmann::json(nullptr);
    e["reference"] = m.reference ? nlohmann::json(*m.reference) : nlohmann::json(nullptr);
    e["tolerance"] = m.tolerance ? nlohmann::json(*m.tolerance) : nlohmann::json(nullptr);
    e["pass"] = m.pass;
    if (!m.unit.empty()) e["unit"] = m.unit;
    if (!m.note.empty()) e["note"] = m.note;
    j[m.name] = e;
  }
  return j;
}

nlohmann::json plot_series(const std::string& label, const std::vector<double>& x, const std::vector<double>& y,
                           const std::string& style) {
  return nlohmann::json{{"label", label}, {"x", x}, {"y", y}, {"style", style}};
}

void render_plots(const std::string& out_dir) {
  const std::string script = std::string(WAVESTRIKE_SCRIPTS_DIR) + "/plot_case.py";
  if (!std::filesystem::exists("/usr/bin/python3") || !std::filesystem::exists(script)) {
    spdlog::warn("plots skipped: /usr/bin/python3 or {} not found", script);
    return;
  }
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out_dir + "' > '" + out_dir + "/plot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) spdlog::warn("plotting failed; see {}/plot.log", out_dir);
}

}  // namespace wavestrike::common
