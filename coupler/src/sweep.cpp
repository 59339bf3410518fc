#include "wavestrike/coupler/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "wavestrike/common/case_file.hpp"

namespace wavestrike::coupler::sweep {

namespace fs = std::filesystem;

namespace {
std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

/// Splits on `sep` outside [...] and {...}.
std::vector<std::string> split_top(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char ch : s) {
    if (ch == '[' || ch == '{') ++depth;
    if (ch == ']' || ch == '}') --depth;
    if (ch == sep && depth == 0) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(trim(cur));
  return out;
}

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream s(key);
  std::string p;
  while (std::getline(s, p, '.')) parts.push_back(p);
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string keys_of(const YAML::Node& map) {
  std::string out;
  for (const auto& kv : map) out += (out.empty() ? "" : ", ") + kv.first.as<std::string>();
  return out;
}

std::string safe(const std::string& s) {
  std::string out;
  for (char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '.' ||
                    ch == '-' || ch == '+';
    out += ok ? ch : '_';
  }
  return out.empty() ? "_" : out;
}

std::optional<double> number(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_number()) return std::nullopt;
  return j.at(key).get<double>();
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

std::string csv_field(const std::string& s) {
  std::string v = s;
  std::replace(v.begin(), v.end(), '\n', ' ');
  std::replace(v.begin(), v.end(), '\r', ' ');
  if (v.find_first_of(",\"") == std::string::npos) return v;
  std::string q = "\"";
  for (char ch : v) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string num(const std::optional<double>& v) { return v ? fmt::format("{:.9g}", *v) : ""; }
}  // namespace

std::string Parameter::label() const {
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : ",") + k;
  return s;
}

Parameter parse_vary(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--vary '" + spec + "': expected KEY=v1,v2,... (or K1,K2=a1:b1,a2:b2,...)");
  Parameter p;
  for (std::string k : split_top(spec.substr(0, eq), ',')) {
    const bool add = !k.empty() && k[0] == '+';
    if (add) k = k.substr(1);
    if (k.empty() || k.front() == '.' || k.back() == '.' || k.find("..") != std::string::npos ||
        k.find_first_of(" \t") != std::string::npos)
      throw std::invalid_argument("--vary '" + spec + "': '" + k + "' is not a dotted key such as numerics.cfl");
    if (std::find(p.keys.begin(), p.keys.end(), k) != p.keys.end())
      throw std::invalid_argument("--vary '" + spec + "': key '" + k + "' given twice");
    p.keys.push_back(k);
    p.add.push_back(add);
  }
  const std::string rest = spec.substr(eq + 1);
  if (trim(rest).empty()) throw std::invalid_argument("--vary '" + spec + "': no values after '='");
  for (const std::string& level : split_top(rest, ',')) {
    std::vector<std::string> values = p.keys.size() == 1 ? std::vector<std::string>{level} : split_top(level, ':');
    if (values.size() != p.keys.size())
      throw std::invalid_argument(fmt::format("--vary '{}': the level '{}' has {} value(s) for {} tied keys (separate "
                                              "the tied keys' values by ':')",
                                              spec, level, values.size(), p.keys.size()));
    for (const auto& v : values)
      if (v.empty()) throw std::invalid_argument("--vary '" + spec + "': an empty value");
    p.levels.push_back(values);
  }
  return p;
}

std::vector<std::vector<std::size_t>> grid(const std::vector<Parameter>& params) {
  std::vector<std::vector<std::size_t>> out{{}};
  for (const Parameter& p : params) {
    std::vector<std::vector<std::size_t>> next;
    for (const auto& head : out)
      for (std::size_t i = 0; i < p.levels.size(); ++i) {
        auto v = head;
        v.push_back(i);
        next.push_back(v);
      }
    out = next;
  }
  return out;
}

std::string run_name(const std::vector<Parameter>& params, const std::vector<std::size_t>& level) {
  auto short_name = [](const std::string& key) {
    const auto parts = split_key(key);
    std::string s = parts.back();
    for (std::size_t i = parts.size() - 1; is_index(s) && i > 0; --i) s = parts[i - 1] + "." + s;
    return s;
  };
  std::map<std::string, int> uses;
  for (const auto& p : params) ++uses[short_name(p.keys.front())];
  std::string name;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Parameter& p = params[i];
    const std::string& key = p.keys.front();
    const std::string label = uses[short_name(key)] > 1 ? key : short_name(key);
    // Tied keys are named by the first key's value, or by all values where the first does not tell the
    // levels apart.
    std::set<std::string> firsts;
    for (const auto& l : p.levels) firsts.insert(l.front());
    const auto& values = p.levels.at(level.at(i));
    std::string value = values.front();
    if (firsts.size() < p.levels.size())
      for (std::size_t k = 1; k < values.size(); ++k) value += "-" + values[k];
    name += (name.empty() ? "" : "_") + safe(label) + "-" + safe(value);
  }
  return name.empty() ? "base" : name;
}

void set_key(YAML::Node root, const std::string& key, const std::string& value, bool add, const std::string& case_file) {
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(fmt::format("--vary {}={}: the value is not valid YAML: {}", key, value, e.msg));
  }
  if (parsed.IsMap()) throw std::invalid_argument(fmt::format("--vary {}={}: give a scalar or a [list]", key, value));
  const auto parts = split_key(key);
  YAML::Node cur;
  cur.reset(root);
  std::string so_far;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    so_far += (so_far.empty() ? "" : ".") + part;
    const bool last = i + 1 == parts.size();
    auto missing = [&](const std::string& why) -> std::invalid_argument {
      return std::invalid_argument(fmt::format("{}: --vary key '{}' does not exist in the case ({}){}", case_file, key,
                                               why, add ? "" : "; write it as '+" + key + "' to add it"));
    };
    YAML::Node next;
    if (cur.IsSequence()) {
      if (!is_index(part))
        throw std::invalid_argument(fmt::format("{}: --vary key '{}': '{}' is a list; give an element's index", case_file,
                                                key, so_far.substr(0, so_far.size() - part.size() - 1)));
      const std::size_t idx = std::stoul(part);
      if (idx >= cur.size()) throw missing(fmt::format("the list has {} elements", cur.size()));
      next.reset(cur[idx]);
      if (last) {
        if (next.IsMap()) throw std::invalid_argument(fmt::format("{}: --vary key '{}' is a section, not a value", case_file, key));
        cur[idx] = parsed;
        return;
      }
    } else if (cur.IsMap()) {
      const YAML::Node& const_cur = cur;
      const YAML::Node found = const_cur[part];
      if (!found.IsDefined()) {
        if (!add) throw missing("no '" + part + "' in '" + (i ? so_far.substr(0, so_far.size() - part.size() - 1) : "the top level") + "'; keys there: " + keys_of(cur));
        if (last) {
          cur[part] = parsed;
          return;
        }
        cur[part] = YAML::Node(YAML::NodeType::Map);
      } else if (last) {
        if (found.IsMap()) throw std::invalid_argument(fmt::format("{}: --vary key '{}' is a section, not a value", case_file, key));
        cur[part] = parsed;
        return;
      }
      next.reset(cur[part]);
    } else {
      throw std::invalid_argument(fmt::format("{}: --vary key '{}': '{}' is a value, not a section", case_file, key,
                                              so_far.substr(0, so_far.size() - part.size() - 1)));
    }
    cur.reset(next);
  }
}

std::vector<std::string> absolutize_paths(YAML::Node root, const std::string& case_dir) {
  std::vector<std::string> changed;
  // Depth-first over the tree; a scalar is rewritten when it is a relative path naming a regular file
  // next to the case (a name or a number does not, unless a file of that very name sits there).
  std::vector<std::pair<YAML::Node, std::string>> stack{{root, ""}};
  while (!stack.empty()) {
    YAML::Node n;
    n.reset(stack.back().first);
    const std::string path = stack.back().second;
    stack.pop_back();
    // Assigning a string to a child node sets that node of the tree in place.
    auto visit = [&](YAML::Node child, const std::string& key) {
      if (child.IsScalar()) {
        const std::string s = child.Scalar();
        std::error_code ec;
        if (!s.empty() && fs::path(s).is_relative() && fs::is_regular_file(fs::path(case_dir) / s, ec)) {
          child = fs::absolute(fs::path(case_dir) / s).lexically_normal().string();
          changed.push_back(key);
        }
      } else if (child.IsMap() || child.IsSequence()) {
        stack.emplace_back(child, key);
      }
    };
    const std::string prefix = path.empty() ? "" : path + ".";
    if (n.IsMap()) {
      for (auto kv : n) visit(kv.second, prefix + kv.first.as<std::string>());
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) visit(n[i], prefix + std::to_string(i));
    }
  }
  return changed;
}

std::string case_copy(const YAML::Node& original, const std::string& case_file, const std::vector<Parameter>& params,
                      const std::vector<std::size_t>& level) {
  YAML::Node copy = YAML::Clone(original);
  for (std::size_t i = 0; i < params.size(); ++i)
    for (std::size_t k = 0; k < params[i].keys.size(); ++k)
      set_key(copy, params[i].keys[k], params[i].levels.at(level.at(i)).at(k), params[i].add[k], case_file);
  absolutize_paths(copy, fs::absolute(case_file).parent_path().string());
  YAML::Emitter e;
  e << copy;
  return std::string("# written by wavestrike sweep from ") + fs::absolute(case_file).string() + "\n" + e.c_str() + "\n";
}

nlohmann::json RunRecord::to_json() const {
  nlohmann::json j{{"status", status}, {"reason", reason}, {"exit_code", exit_code}, {"wall_s", wall_s},
                   {"timeout_s", timeout_s}};
  nlohmann::json m = nlohmann::json::array();
  auto opt = [](const auto& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  for (const auto& x : metrics)
    m.push_back({{"name", x.name}, {"value", opt(x.value)}, {"reference", opt(x.reference)},
                 {"tolerance", opt(x.tolerance)}, {"error", opt(x.error)}, {"pass", opt(x.pass)}, {"unit", x.unit}});
  j["metrics"] = m;
  return j;
}

RunRecord RunRecord::from_json(const nlohmann::json& j) {
  RunRecord r;
  r.status = j.at("status").get<std::string>();
  r.reason = j.value("reason", "");
  r.exit_code = j.value("exit_code", 0);
  r.wall_s = j.value("wall_s", 0.0);
  r.timeout_s = j.value("timeout_s", 0.0);
  for (const auto& m : j.value("metrics", nlohmann::json::array())) {
    MetricValue v;
    v.name = m.at("name").get<std::string>();
    v.value = number(m, "value");
    v.reference = number(m, "reference");
    v.tolerance = number(m, "tolerance");
    v.error = number(m, "error");
    if (m.contains("pass") && m.at("pass").is_boolean()) v.pass = m.at("pass").get<bool>();
    v.unit = m.value("unit", "");
    r.metrics.push_back(v);
  }
  return r;
}

std::vector<MetricValue> read_metrics(const nlohmann::json& summary) {
  std::vector<std::pair<std::string, const nlohmann::json*>> sides;
  if (!summary.is_object() || !summary.contains("metrics") || !summary.at("metrics").is_object()) return {};
  const auto& m = summary.at("metrics");
  if (summary.contains("participants")) {  // a coupled job's combined summary: {sph: {...}, fe: {...}}
    for (const char* side : {"sph", "fe"})
      if (m.contains(side) && m.at(side).is_object()) sides.emplace_back(side, &m.at(side));
  } else {
    sides.emplace_back("", &m);
  }
  std::map<std::string, int> uses;
  for (const auto& [side, j] : sides)
    for (const auto& kv : j->items()) ++uses[kv.key()];
  std::vector<MetricValue> out;
  for (const auto& [side, j] : sides)
    for (const auto& kv : j->items()) {
      MetricValue v;
      v.name = (uses[kv.key()] > 1 ? side + "." : std::string()) + kv.key();
      const auto& e = kv.value();
      v.value = number(e, "value");
      v.reference = number(e, "reference");
      v.tolerance = number(e, "tolerance");
      if (e.is_object() && e.contains("pass") && e.at("pass").is_boolean()) v.pass = e.at("pass").get<bool>();
      if (e.is_object() && e.contains("unit") && e.at("unit").is_string()) v.unit = e.at("unit").get<std::string>();
      if (v.value && v.reference) v.error = std::abs(*v.value - *v.reference);
      out.push_back(v);
    }
  return out;
}

std::string failure_reason(const std::string& run_dir, int exit_code, const std::string& log_text) {
  for (const char* f : {"summary.json", "sph/summary.json", "fe/summary.json"}) {
    const auto j = read_json(fs::path(run_dir) / f);
    if (j.is_object() && j.contains("failure") && j.at("failure").is_object() &&
        j.at("failure").contains("reason") && j.at("failure").at("reason").is_string())
      return j.at("failure").at("reason").get<std::string>();
  }
  // The log: the most specific line wins (a coupled job's reason, a rejected key, an error line).
  static const std::regex level(R"(^\[[^\]]+\] (error|critical|warning): )");
  // A failing participant prints its reason, and the coupler prints the same reason relayed ("coupler rank 0,
  // window 5: fe rank 0 stopped the job in window 5: ..."); which line mpirun writes first is a race, so the
  // participant's own line wins over a relayed one.
  std::string coupling, coupling_relayed, key_error, mpirun, error_line;
  std::istringstream in(log_text);
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && line.back() == '\r') line.pop_back();
    const auto cr = line.rfind('\r');  // progress lines overwrite themselves with \r
    if (cr != std::string::npos) line = line.substr(cr + 1);
    std::smatch m;
    const bool is_error = std::regex_search(line, m, level) && m[1] != "warning";
    const std::string text = is_error ? m.suffix().str() : line;
    if (auto p = text.find("wavestrike-coupling: "); p != std::string::npos) {
      const std::string reason = text.substr(p + 21);
      std::string& slot = reason.find(" stopped the job") != std::string::npos ? coupling_relayed : coupling;
      if (slot.empty()) slot = reason;
    }
    else if (text.find(": key '") != std::string::npos && key_error.empty())
      key_error = text;
    else if (auto q = text.find("mpirun noticed that "); q != std::string::npos && mpirun.empty())
      mpirun = text.substr(q + 20);  // a killed process: "process rank 2 ... exited on signal 9 (Killed). [rank 2 = fe]"
    else if (is_error && error_line.empty())
      error_line = text;
  }
  if (!coupling.empty()) return coupling;
  if (!coupling_relayed.empty()) return coupling_relayed;
  if (!key_error.empty()) return key_error;
  if (!mpirun.empty()) return mpirun;
  if (!error_line.empty()) return error_line;
  return fmt::format("exit code {}", exit_code);
}

bool is_finished(const std::string& run_dir, double timeout_s) {
  const auto rec = read_json(fs::path(run_dir) / "sweep_run.json");
  if (rec.is_object() && rec.contains("status")) {
    if (rec.at("status") != "timeout") return true;
    // A run cut off by the limit is run again under a longer (or no) limit.
    const double before = rec.value("timeout_s", 0.0);
    return timeout_s > 0 && timeout_s <= before;
  }
  const auto s = read_json(fs::path(run_dir) / "summary.json");
  return s.is_object() && s.contains("status") && (s.at("status") == "ok" || s.at("status") == "failed");
}

std::string csv_table(const std::vector<Parameter>& params, const std::vector<std::vector<std::size_t>>& points,
                      const std::vector<std::string>& run_names, const std::vector<RunRecord>& records) {
  // Metric names in the order first seen.
  std::vector<std::string> names;
  for (const auto& r : records)
    for (const auto& m : r.metrics)
      if (std::find(names.begin(), names.end(), m.name) == names.end()) names.push_back(m.name);
  std::string out;
  std::vector<std::string> header;
  for (const auto& p : params)
    for (const auto& k : p.keys) header.push_back(k);
  for (const char* h : {"run", "status", "reason", "exit_code", "wall_s"}) header.push_back(h);
  for (const auto& n : names)
    for (const char* suffix : {"", "_reference", "_error", "_pass"}) header.push_back(n + suffix);
  for (std::size_t i = 0; i < header.size(); ++i) out += (i ? "," : "") + csv_field(header[i]);
  out += "\n";
  for (std::size_t r = 0; r < records.size(); ++r) {
    std::vector<std::string> row;
    for (std::size_t i = 0; i < params.size(); ++i)
      for (const auto& v : params[i].levels.at(points[r].at(i))) row.push_back(v);
    const RunRecord& rec = records[r];
    row.push_back(run_names[r]);
    row.push_back(rec.status);
    row.push_back(rec.reason);
    row.push_back(std::to_string(rec.exit_code));
    row.push_back(fmt::format("{:.3f}", rec.wall_s));
    for (const auto& n : names) {
      auto it = std::find_if(rec.metrics.begin(), rec.metrics.end(), [&](const MetricValue& m) { return m.name == n; });
      if (it == rec.metrics.end()) {
        row.insert(row.end(), {"", "", "", ""});
        continue;
      }
      row.push_back(num(it->value));
      row.push_back(num(it->reference));
      row.push_back(num(it->error));
      row.push_back(it->pass ? (*it->pass ? "true" : "false") : "");
    }
    for (std::size_t i = 0; i < row.size(); ++i) out += (i ? "," : "") + csv_field(row[i]);
    out += "\n";
  }
  return out;
}

}  // namespace wavestrike::coupler::sweep
