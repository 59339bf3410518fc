#pragma once
// Case-file loading: a thin, validating view of a YAML document.
//
// Every user-facing number is validated on load (DESIGN.md, "Units and conventions"): a wrong type, a
// missing key, an unknown key, an out-of-range or inconsistent value raises CaseError, which names the
// file, the line, the key (as a dotted path) and what is allowed. Programs catch it, print it and exit
// with code 2 before anything is written.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace wavestrike::common {

/// Exit code of every program for invalid input (bad case file, bad command line).
inline constexpr int kExitBadInput = 2;
/// Exit code for a run stopped by a failure check (instability, NaN, ...).
inline constexpr int kExitRunFailed = 3;

/// Invalid input. what() is the full message: "FILE:LINE: key 'a.b': problem (allowed: ...)".
class CaseError : public std::runtime_error {
 public:
  CaseError(std::string file, int line, std::string key, const std::string& problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based; 0 when unknown
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// Closed/open bounds for a number read from a case file.
struct Bounds {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;

  static Bounds any() { return {}; }
  static Bounds positive() { return {0.0, std::nullopt, true, false}; }
  static Bounds non_negative() { return {0.0, std::nullopt, false, false}; }
  static Bounds closed(double a, double b) { return {a, b, false, false}; }
  static Bounds at_least(double a) { return {a, std::nullopt, false, false}; }
  bool contains(double v) const;
  std::string describe() const;  ///< e.g. "> 0", "in [0, 1]"
};

/// A node of a case file that knows its file and its dotted key path, so that every error can say where.
class CaseNode {
 public:
  /// Parses FILE. A missing file or a YAML syntax error is a CaseError with the line.
  static CaseNode load_file(const std::string& path);
  /// Parses text (tests); `file` is the name used in messages.
  static CaseNode load_string(const std::string& text, const std::string& file);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  int line() const;  ///< 1-based line of this node
  const YAML::Node& yaml() const { return node_; }

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  bool has(const std::string& key) const;

  /// Rejects every key of this mapping not in `allowed`, naming the allowed keys.
  void allow_keys(std::initializer_list<const char*> allowed) const;
  void allow_keys(const std::vector<std::string>& allowed) const;

  /// Required child (any kind).
  CaseNode child(const std::string& key) const;
  /// Required mapping child.
  CaseNode map(const std::string& key) const;
  /// Optional mapping child.
  std::optional<CaseNode> optional_map(const std::string& key) const;
  /// Elements of a required sequence child (each as a CaseNode with path key[i]).
  std::vector<CaseNode> sequence(const std::string& key) const;
  std::vector<CaseNode> items() const;  ///< this node as a sequence

  double real(const std::string& key, Bounds b = Bounds::any()) const;
  double real_or(const std::string& key, double fallback, Bounds b = Bounds::any()) const;
  long long integer(const std::string& key, Bounds b = Bounds::any()) const;
  long long integer_or(const std::string& key, long long fallback, Bounds b = Bounds::any()) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text_or(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `choices`.
  std::string choice(const std::string& key, std::initializer_list<const char*> choices) const;
  std::string choice_or(const std::string& key, const std::string& fallback,
                        std::initializer_list<const char*> choices) const;
  /// A sequence of exactly n numbers, each within b.
  std::vector<double> reals(const std::string& key, std::size_t n, Bounds b = Bounds::any()) const;
  std::vector<double> reals_or(const std::string& key, std::vector<double> fallback, std::size_t n,
                               Bounds b = Bounds::any()) const;
  /// A sequence of numbers of any length >= min_len.
  std::vector<double> real_list(const std::string& key, std::size_t min_len = 1,
                                Bounds b = Bounds::any()) const;

  /// Error about `key` of this node (the line of the key's value if present, else this node's line).
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  /// Error about this node itself.
  [[noreturn]] void fail_here(const std::string& problem) const;

  /// A key shared by the sections of a coupled case (`dimension`, `gravity`, `time.end`), written once
  /// at the top: where this mapping lacks `key` it takes `from.from_key` (errors about it then name the
  /// line it was written on); where it has both and they differ (numbers compared as numbers, sequences
  /// element by element), a CaseError names both keys and lines. Nothing happens when `from` lacks it.
  void inherit(const std::string& key, const CaseNode& from, const std::string& from_key) const;
  /// This mapping's child `key`, made an empty mapping first where it is missing (for inherit()).
  CaseNode map_or_empty(const std::string& key) const;

  /// A path resolved relative to the directory of the case file.
  std::string resolve_path(const std::string& relative) const;

 private:
  CaseNode(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}
  std::string key_path(const std::string& key) const;
  YAML::Node raw(const std::string& key) const;
  double scalar_real(const YAML::Node& n, const std::string& key, Bounds b) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// FNV-1a 64-bit hash of a file's bytes (the coupler's case-hash handshake).
unsigned long long hash_file(const std::string& path);

}  // namespace wavestrike::common
