// wavestrike-fe: the explicit FE program, stand-alone (see fe/README.md) or, for a case with a
// `structure:` section, the structure back end of a coupled job (coupled_run.cpp).
#include "coupled_run.hpp"
#include "wavestrike/fe/io/program.hpp"

int main(int argc, char** argv) {
  if (argc > 1 && wavestrike::fe::is_coupled_case(argv[1])) return wavestrike::fe::run_coupled(argc, argv);
  return wavestrike::fe::run_program(argc, argv);
}
