#pragma once
// The files every run writes (DESIGN.md, "Files a run writes"): history.csv and summary.json, plus the
// output folder itself.

#include <nlohmann/json.hpp>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace wavestrike::common {

/// Creates DIR (and parents). Called only after the case has been validated, so bad input writes nothing.
void make_output_dir(const std::string& dir);

/// Writes a file atomically: DIR/name.tmp then rename.
void write_text_atomic(const std::string& path, const std::string& text);

/// history.csv: one header line "name [unit],...", then one row per output time, flushed per row.
class HistoryWriter {
 public:
  struct Column {
    std::string name, unit;
  };
  HistoryWriter() = default;
  HistoryWriter(const std::string& path, std::vector<Column> columns, bool append = false);
  ~HistoryWriter();
  HistoryWriter(const HistoryWriter&) = delete;
  HistoryWriter& operator=(const HistoryWriter&) = delete;
  HistoryWriter(HistoryWriter&&) noexcept;
  HistoryWriter& operator=(HistoryWriter&&) noexcept;
  void row(const std::vector<double>& values);
  std::size_t columns() const { return columns_.size(); }
  bool is_open() const { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
  std::vector<Column> columns_;
  std::string path_;
};

/// Reads a CSV of numbers with one header line (history files, reference data). '#' lines are skipped.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /// Column by header name; a name "x [m]" matches "x". Throws std::runtime_error if absent.
  std::vector<double> column(const std::string& name) const;
  static CsvTable read(const std::string& path);
};

/// A named case metric with its reference: pass = |value - reference| <= tolerance unless given.
struct Metric {
  std::string name;
  double value = 0.0;
  std::optional<double> reference;
  std::optional<double> tolerance;
  bool pass = true;
  std::string unit;
  std::string note;  ///< how the metric is defined / where the reference comes from
};

nlohmann::json metrics_to_json(const std::vector<Metric>& metrics);

/// One curve of a plot that summary.json describes ("plots": file, title, xlabel, ylabel, series);
/// style "line" or "points".
nlohmann::json plot_series(const std::string& label, const std::vector<double>& x, const std::vector<double>& y,
                           const std::string& style);

/// Renders the plots described in OUT_DIR/summary.json (and a page of the history columns) with
/// scripts/plot_case.py under Debian's /usr/bin/python3; a missing python or a failed plot is a
/// warning (the run's results stand without their pictures), logged in OUT_DIR/plot.log.
void render_plots(const std::string& out_dir);

}  // namespace wavestrike::common
