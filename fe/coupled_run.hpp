#pragma once
// wavestrike-fe as the structure back end of a coupled job (a case whose `structure:` section holds the
// FE model). Only this file and main.cpp see the coupling client; the FE library never does.
#include <string>

namespace wavestrike::fe {
/// True if the case file has a top-level `structure:` section (a coupled case).
bool is_coupled_case(const std::string& case_file);
/// Joins the coupled job, advances the windows the coupler decides, returns the exit code.
int run_coupled(int argc, char** argv);
}  // namespace wavestrike::fe
