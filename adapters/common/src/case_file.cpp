#include "wavestrike/common/case_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace wavestrike::common {

namespace {
std::string format_message(const std::string& file, int line, const std::string& key,
                           const std::string& problem) {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ":" << line;
  s << ": ";
  if (!key.empty()) s << "key '" << key << "': ";
  s << problem;
  return s.str();
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i];
  return out;
}

std::string fmt_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

CaseError::CaseError(std::string file, int line, std::string key, const std::string& problem)
    : std::runtime_error(format_message(file, line, key, problem)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

bool Bounds::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string Bounds::describe() const {
  if (lo && hi)
    return std::string("in ") + (lo_open ? "(" : "[") + fmt_number(*lo) + ", " + fmt_number(*hi) +
           (hi_open ? ")" : "]");
  if (lo) return std::string(lo_open ? "> " : ">= ") + fmt_number(*lo);
  if (hi) return std::string(hi_open ? "< " : "<= ") + fmt_number(*hi);
  return "a finite number";
}

CaseNode CaseNode::load_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw CaseError(path, 0, "", "case file not found");
  std::ifstream in(path);
  if (!in) throw CaseError(path, 0, "", "case file cannot be read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return load_string(buffer.str(), path);
}

CaseNode CaseNode::load_string(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw CaseError(file, e.mark.is_null() ? 0 : e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw CaseError(file, 1, "", "a case file must be a YAML mapping of keys");
  return CaseNode(root, file, "");
}

int CaseNode::line() const {
  const YAML::Mark m = node_.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

std::string CaseNode::key_path(const std::string& key) const {
  if (path_.empty()) return key;
  if (!key.empty() && key.front() == '[') return path_ + key;
  return path_ + "." + key;
}

bool CaseNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node CaseNode::raw(const std::string& key) const {
  if (!node_.IsMap()) fail_here("expected a mapping of keys");
  return node_[key];
}

void CaseNode::fail(const std::string& key, const std::string& problem) const {
  int line_no = this->line();
  if (node_.IsMap()) {
    const YAML::Node n = node_[key];
    if (n.IsDefined() && !n.Mark().is_null()) line_no = n.Mark().line + 1;
  }
  throw CaseError(file_, line_no, key_path(key), problem);
}

namespace {
bool same_value(const YAML::Node& a, const YAML::Node& b) {
  if (a.IsScalar() && b.IsScalar()) {
    try {
      return a.as<double>() == b.as<double>();
    } catch (const YAML::Exception&) {
      return a.Scalar() == b.Scalar();
    }
  }
  if (a.IsSequence() && b.IsSequence()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same_value(a[i], b[i])) return false;
    return true;
  }
  return false;
}

std::string flow(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}
}  // namespace

void CaseNode::inherit(const std::string& key, const CaseNode& from, const std::string& from_key) const {
  if (!node_.IsMap()) fail_here("expected a mapping of keys");
  if (!from.has(from_key)) return;
  const YAML::Node shared = from.raw(from_key);
  const YAML::Node own = raw(key);
  if (!own.IsDefined() || own.IsNull()) {
    YAML::Node target = node_;  // a handle on the same document
    target[key] = shared;
    return;
  }
  if (!same_value(own, shared)) {
    const int from_line = shared.Mark().is_null() ? from.line() : shared.Mark().line + 1;
    fail(key, fmt::format("{} differs from '{}' = {} at line {}: a key shared by the fluid and the structure is "
                          "written once, at the top of the case (or repeated with the same value)",
                          flow(own), from.key_path(from_key), flow(shared), from_line));
  }
}

CaseNode CaseNode::map_or_empty(const std::string& key) const {
  if (!node_.IsMap()) fail_here("expected a mapping of keys");
  const YAML::Node n = raw(key);
  if (!n.IsDefined() || n.IsNull()) {
    YAML::Node target = node_;
    target[key] = YAML::Node(YAML::NodeType::Map);
  }
  return map(key);
}

void CaseNode::fail_here(const std::string& problem) const {
  throw CaseError(file_, line(), path_, problem);
}

void CaseNode::allow_keys(std::initializer_list<const char*> allowed) const {
  allow_keys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void CaseNode::allow_keys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) fail_here("expected a mapping with keys: " + join(allowed));
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || (a == k);
    if (!ok) {
      const YAML::Mark m = kv.first.Mark();
      throw CaseError(file_, m.is_null() ? line() : m.line + 1, key_path(k),
                      "unknown key (allowed: " + join(allowed) + ")");
    }
  }
}

CaseNode CaseNode::child(const std::string& key) const {
  const YAML::Node n = raw(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required key");
  return CaseNode(n, file_, key_path(key));
}

CaseNode CaseNode::map(const std::string& key) const {
  CaseNode c = child(key);
  if (!c.is_map()) fail(key, "expected a mapping of keys");
  return c;
}

std::optional<CaseNode> CaseNode::optional_map(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return map(key);
}

std::vector<CaseNode> CaseNode::items() const {
  if (!node_.IsSequence()) fail_here("expected a list");
  std::vector<CaseNode> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.push_back(CaseNode(node_[i], file_, path_ + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<CaseNode> CaseNode::sequence(const std::string& key) const {
  CaseNode c = child(key);
  if (!c.is_sequence()) fail(key, "expected a list");
  return c.items();
}

double CaseNode::scalar_real(const YAML::Node& n, const std::string& key, Bounds b) const {
  if (!n.IsScalar()) fail(key, "expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!b.contains(v)) fail(key, "value " + n.Scalar() + " is out of range (allowed: " + b.describe() + ")");
  return v;
}

double CaseNode::real(const std::string& key, Bounds b) const {
  const YAML::Node n = raw(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required key (a number " + b.describe() + ")");
  return scalar_real(n, key, b);
}

double CaseNode::real_or(const std::string& key, double fallback, Bounds b) const {
  return has(key) ? real(key, b) : fallback;
}

long long CaseNode::integer(const std::string& key, Bounds b) const {
  const YAML::Node n = raw(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required key (an integer " + b.describe() + ")");
  if (!n.IsScalar()) fail(key, "expected an integer");
  long long v = 0;
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer, got '" + n.Scalar() + "'");
  }
  if (!b.contains(static_cast<double>(v)))
    fail(key, "value " + n.Scalar() + " is out of range (allowed: " + b.describe() + ")");
  return v;
}

long long CaseNode::integer_or(const std::string& key, long long fallback, Bounds b) const {
  return has(key) ? integer(key, b) : fallback;
}

bool CaseNode::boolean_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node n = raw(key);
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(key, "expected true or false, got '" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "'");
}

std::string CaseNode::text(const std::string& key) const {
  const YAML::Node n = raw(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required key (a string)");
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}

std::string CaseNode::text_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::string CaseNode::choice(const std::string& key, std::initializer_list<const char*> choices) const {
  const std::string v = text(key);
  std::vector<std::string> all(choices.begin(), choices.end());
  for (const auto& c : all)
    if (c == v) return v;
  fail(key, "'" + v + "' is not one of the allowed values (allowed: " + join(all) + ")");
}

std::string CaseNode::choice_or(const std::string& key, const std::string& fallback,
                                std::initializer_list<const char*> choices) const {
  return has(key) ? choice(key, choices) : fallback;
}

std::vector<double> CaseNode::real_list(const std::string& key, std::size_t min_len, Bounds b) const {
  const YAML::Node n = raw(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing required key (a list of numbers)");
  if (!n.IsSequence()) fail(key, "expected a list of numbers like [1.0, 2.0]");
  if (n.size() < min_len) fail(key, "expected at least " + std::to_string(min_len) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    double v = 0.0;
    if (!e.IsScalar()) fail(key, "element " + std::to_string(i) + " is not a number");
    try {
      v = e.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "element " + std::to_string(i) + " is not a number ('" + e.Scalar() + "')");
    }
    if (!b.contains(v))
      fail(key, "element " + std::to_string(i) + " = " + e.Scalar() + " is out of range (allowed: " +
                    b.describe() + ")");
    out.push_back(v);
  }
  return out;
}

std::vector<double> CaseNode::reals(const std::string& key, std::size_t n, Bounds b) const {
  std::vector<double> v = real_list(key, 0, b);
  if (v.size() != n)
    fail(key, "expected " + std::to_string(n) + " numbers (one per dimension), got " +
                  std::to_string(v.size()));
  return v;
}

std::vector<double> CaseNode::reals_or(const std::string& key, std::vector<double> fallback, std::size_t n,
                                       Bounds b) const {
  return has(key) ? reals(key, n, b) : fallback;
}

std::string CaseNode::resolve_path(const std::string& relative) const {
  std::filesystem::path p(relative);
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(file_).parent_path() / p).lexically_normal().string();
}

unsigned long long hash_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned long long h = 14695981039346656037ull;  // FNV-1a 64-bit offset basis
  char c;
  while (in.get(c)) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace wavestrike::common
