// wavestrike-fe: the explicit FE program, stand-alone (see fe/README.md) or, for a case with a
// `structure:` section, the structure back end of a coupled job (coupled_run.cpp).
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "coupled_run.hpp"
#include "wavestrike/common/case_file.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/io/program.hpp"

namespace {
bool has_flag(int argc, char** argv, const char* flag) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], flag) == 0) return true;
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  const char* case_arg = nullptr;  // the first argument that is not an option
  for (int i = 1; i < argc && !case_arg; ++i)
    if (argv[i][0] != '-') case_arg = argv[i];
  if (case_arg && has_flag(argc, argv, "--check") && wavestrike::fe::is_coupled_case(case_arg)) {
    // The launcher's preflight: validate the structure section of a coupled case, without MPI (the
    // structure back-end runner's --check).
    return wavestrike::fe::run_coupled(argc, argv);
  }
  if (argc > 1 && wavestrike::fe::is_coupled_case(argv[1])) {
    if (std::getenv("OMPI_COMM_WORLD_SIZE") == nullptr) {
      std::fprintf(stderr,
                   "[wavestrike-fe] error: %s: the case is coupled (it has a structure section); run it with "
                   "`wavestrike run %s --out DIR`\n",
                   argv[1], argv[1]);
      return wavestrike::common::kExitBadInput;
    }
    return wavestrike::fe::run_coupled(argc, argv);
  }
  return wavestrike::fe::run_program(argc, argv);
}
