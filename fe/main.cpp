// wavestrike-fe: the stand-alone explicit FE program (see fe/README.md).
#include "wavestrike/fe/io/program.hpp"

int main(int argc, char** argv) { return wavestrike::fe::run_program(argc, argv); }
