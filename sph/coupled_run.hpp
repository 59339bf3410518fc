#pragma once
// wavestrike-sph as the SPH participant of a coupled job (a case with a `structure:` section). Only
// this file and main.cpp of the SPH program see the coupling client; the SPH library never does.
#include <string>

#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/run.hpp"

namespace wavestrike::sph {
/// Joins the coupled job, runs the windows the coupler decides, and returns the exit code.
int run_coupled(const std::string& case_file, RunOptions options, int& argc, char**& argv);
}  // namespace wavestrike::sph
