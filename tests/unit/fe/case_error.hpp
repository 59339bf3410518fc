#pragma once
// Shared by the FE unit tests of case files: the message a bad case text is refused with.
#include <string>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/fe/case_spec.hpp"

namespace wavestrike::fe::test {

/// The CaseError message of loading `text` as bad.yaml, or "" if it loads.
inline std::string error_of(const std::string& text) {
  try {
    load_case_string(text, "bad.yaml");
  } catch (const common::CaseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace wavestrike::fe::test
