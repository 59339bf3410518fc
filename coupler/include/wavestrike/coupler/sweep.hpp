#pragma once
// `wavestrike sweep CASE --vary KEY=v1,v2 [--vary ...] --out DIR`: a case run over a grid of settings
// (speed against accuracy, and where a method stops working). Each grid point is a copy of the case
// with the varied keys set, DIR/<run-name>/case.yaml, run by `wavestrike run` into DIR/<run-name>/;
// DIR/sweep.csv has one row per point (parameters, status, failure reason, exit code, wall time, every
// metric) and scripts/plot_sweep.py draws DIR/sweep.png from it. The pure parts (the --vary grammar,
// the grid, run names, the case copy, reading a finished run, the table) are here and unit-tested; the
// driver that starts the runs is run_sweep.

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace wavestrike::coupler::sweep {

/// One axis of the grid: one key, or several keys tied together (they take their i-th values at once,
/// e.g. the particle spacing and the contact layer's dp_avg).
///   `KEY=v1,v2,...`                   one key
///   `K1,K2=a1:b1,a2:b2,...`           tied keys: level i sets K1 = ai, K2 = bi
///   `+KEY=...`                        the key may be absent from the case (it is added; its parent
///                                     mappings are created); without '+' an absent key is an error
/// KEY is a dotted path into the case YAML; a sequence element is its index (`geometry.fluid.0.box`).
/// A value is a YAML scalar or a flow sequence (`[0, 1]`); commas inside brackets do not split.
struct Parameter {
  std::vector<std::string> keys;
  std::vector<bool> add;                         ///< per key: '+' given
  std::vector<std::vector<std::string>> levels;  ///< levels[i][k]: the value of keys[k] at level i
  std::string label() const;                     ///< the keys joined by ','
};

/// Parses one --vary argument. Throws std::invalid_argument naming what is wrong.
Parameter parse_vary(const std::string& spec);

/// Every combination of levels, the first parameter varying slowest.
std::vector<std::vector<std::size_t>> grid(const std::vector<Parameter>& params);

/// A filesystem-safe folder name from the values at a point, e.g. `particle_spacing-0.01_cfl-0.4`
/// (the last component of the first key of each parameter; the full key where two parameters share it).
std::string run_name(const std::vector<Parameter>& params, const std::vector<std::size_t>& level);

/// Sets the dotted `key` of `root` to `value` (parsed as YAML). A missing key (or index) is a
/// std::invalid_argument naming the key and the case file, unless `add` (then mappings are created).
/// The key must name a scalar or a sequence, not a mapping (a typo one level up would replace a section).
void set_key(YAML::Node root, const std::string& key, const std::string& value, bool add, const std::string& case_file);

/// The case copy is written in another folder, so every relative path in it must still name what it
/// named in the original: every string scalar that names an existing file relative to `case_dir` (the
/// way CaseNode::resolve_path reads reference CSVs and meshes) becomes absolute. Returns the keys changed.
std::vector<std::string> absolutize_paths(YAML::Node root, const std::string& case_dir);

/// The text of the case copy at one grid point: the original with the point's values set and relative
/// file paths made absolute.
std::string case_copy(const YAML::Node& original, const std::string& case_file, const std::vector<Parameter>& params,
                      const std::vector<std::size_t>& level);

/// One metric of a finished run. error = |value - reference| (absolute, in the metric's unit); empty
/// when there is no reference or no value.
struct MetricValue {
  std::string name;
  std::optional<double> value, reference, tolerance, error;
  std::optional<bool> pass;
  std::string unit;
};

/// The result of one grid point, as the sweep records it in DIR/<run-name>/sweep_run.json.
struct RunRecord {
  std::string status;  ///< ok | failed | refused (exit 2: the case was rejected before it ran) | timeout
  std::string reason;  ///< empty when ok
  int exit_code = 0;
  double wall_s = 0;
  double timeout_s = 0;  ///< the per-run limit it ran under (0: none)
  std::vector<MetricValue> metrics;
  nlohmann::json to_json() const;
  static RunRecord from_json(const nlohmann::json& j);
};

/// The metrics of a summary.json: a fluid-only run's {name: {...}}, or a coupled run's
/// {sph: {...}, fe: {...}} (names prefixed `sph.`/`fe.` only where both sides have one of that name).
std::vector<MetricValue> read_metrics(const nlohmann::json& summary);

/// Why a run failed: summary.json failure.reason, then a participant's summary (sph/, fe/), then the
/// log's last error line (a coupled job's `wavestrike-coupling: ...`, a rejected key's `file:line: key
/// ...`), else the exit code.
std::string failure_reason(const std::string& run_dir, int exit_code, const std::string& log_text);

/// True when DIR/<run> holds a finished result that a resumed sweep keeps: a sweep_run.json (not a
/// timeout under a shorter limit than `timeout_s`), or a summary.json with status ok or failed.
bool is_finished(const std::string& run_dir, double timeout_s);

/// sweep.csv: one column per parameter key (tied keys each get their column), then run, status, reason,
/// exit_code, wall_s, and per metric NAME, NAME_reference, NAME_error (|value - reference|), NAME_pass.
std::string csv_table(const std::vector<Parameter>& params, const std::vector<std::vector<std::size_t>>& points,
                      const std::vector<std::string>& run_names, const std::vector<RunRecord>& records);

struct Options {
  std::string case_file, out_dir;
  std::vector<std::string> vary, metrics;
  double timeout_s = 0;  ///< per run; 0: none
  int cores = 1;
  int sph_ranks = 1;
  std::string sph_program;  ///< passed to `wavestrike run --sph-program` when set
  bool plot = true;
  bool dry_run = false;      ///< list the runs (kept or to run) and the command of each; write nothing
  std::string launcher;      ///< the `wavestrike` program (the sweep's own executable)
  std::string plot_script;   ///< scripts/plot_sweep.py
};

/// Runs the sweep; returns 0 when every run finished (ok or failed: a failed setting is a result),
/// 2 for bad input (nothing run), 3 when the sweep itself could not go on.
int run_sweep(const Options& o);

/// Adds the `sweep` subcommand to the launcher's command line (coupler/src/sweep_cli.cpp, linked into
/// `wavestrike` only); its options fill `o`.
CLI::App* add_command(CLI::App& app, Options& o);

}  // namespace wavestrike::coupler::sweep
