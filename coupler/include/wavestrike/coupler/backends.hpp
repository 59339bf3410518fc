#pragma once
// The structure back ends a case may name (`structure.backend`), and the program that runs each.
// A back end is one program built on the structure back-end runner (adapters/structure/backend.hpp or
// backend.h, adapters/structure/README.md); this table names it for the launcher (one line each).
// Every program of the runner answers --check.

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
    {"fake", "wavestrike-fake-fe", "prescribed node motion or free point masses, for tests of the coupling", true},
    {"c_example", "wavestrike-c-example", "free point masses: the C interface's example back end", true},
    {"calculix", "wavestrike-ccx", "CalculiX ccx 2.20 with the coupling patch (adapters/calculix; built when its source is there)", true},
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
