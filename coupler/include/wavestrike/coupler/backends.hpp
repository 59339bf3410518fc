#pragma once
// The structure back ends a case may name (`structure.backend`), and the program that runs each.
// This table is the one place to change: a new back end is one adapter program (see adapters/) plus
// one line here.

#include <string>

namespace wavestrike::coupler {

struct Backend {
  const char* name;     ///< the value of structure.backend
  const char* program;  ///< the executable, found next to the `wavestrike` launcher
  const char* what;
  bool has_check;       ///< `program --check CASE` validates the structure section (the launcher runs it first)
};

inline constexpr Backend kBackends[] = {
    {"fe", "wavestrike-fe", "wavestrike's explicit FE program", true},
    {"fake", "wavestrike-fake-fe", "prescribed node motion, for tests of the coupling", false},
};

/// The back end called `name`, or nullptr.
inline const Backend* find_backend(const std::string& name) {
  for (const Backend& b : kBackends)
    if (name == b.name) return &b;
  return nullptr;
}

/// "fe, fake": for error messages.
inline std::string backend_names() {
  std::string s;
  for (const Backend& b : kBackends) {
    if (!s.empty()) s += ", ";
    s += b.name;
  }
  return s;
}

}  // namespace wavestrike::coupler
