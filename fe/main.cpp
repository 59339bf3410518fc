// wavestrike-fe: the explicit FE program, stand-alone (see fe/README.md) or, for a case with a
// `structure:` section, the structure back end of a coupled job (coupled_run.cpp).
#include <cstdio>
#include <cstdlib>

#include "coupled_run.hpp"
#include "wavestrike/common/case_file.hpp"
#include "wavestrike/fe/io/program.hpp"

int main(int argc, char** argv) {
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
