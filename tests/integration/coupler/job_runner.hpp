#pragma once
// Runs one coupled MPI job (or the launcher) for the integration tests and captures what it printed,
// its exit code and how long it took. Paths of the programs come from CMake (compile definitions).

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace wavestrike::test {

struct JobResult {
  int exit_code = -1;
  double wall_s = 0.0;
  std::string output;  ///< stdout and stderr of every process
};

inline JobResult run_command(const std::string& command) {
  JobResult r;
  const auto start = std::chrono::steady_clock::now();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) r.output += buffer;
  const int status = pclose(pipe);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

/// mpirun flags every test job needs: root (containers), more ranks than cores, a hard time limit.
inline std::string mpirun_prefix(int timeout_s = 30) {
  std::string s = std::string(WAVESTRIKE_MPIEXEC) + " --oversubscribe --timeout " + std::to_string(timeout_s) +
                  " --mca mpi_yield_when_idle 1";
  if (geteuid() == 0) s += " --allow-run-as-root";
  return s;
}

/// The coupler + Ns fake SPH + the fake FE in one MPMD line. sph_case lets a test give SPH another file.
inline JobResult run_fake_job(const std::string& dir, const std::string& case_file, int sph_ranks = 1,
                              const std::string& sph_case = "", int fe_ranks = 1) {
  const std::string sc = sph_case.empty() ? case_file : sph_case;
  const std::string cmd = mpirun_prefix() + " -np 1 " + WAVESTRIKE_COUPLER_EXE + " " + case_file + " --out " + dir +
                          "/coupler : -np " + std::to_string(sph_ranks) + " " + WAVESTRIKE_FAKE_SPH_EXE + " " + sc +
                          " --out " + dir + "/sph : -np " + std::to_string(fe_ranks) + " " + WAVESTRIKE_FAKE_FE_EXE + " " + case_file + " --out " +
                          dir + "/fe";
  return run_command(cmd);
}

/// A fresh folder for one test under the build tree.
inline std::string test_dir(const std::string& name) {
  const auto d = std::filesystem::path(WAVESTRIKE_TEST_TMP) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

inline std::string write_file(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": missing");
  return nlohmann::json::parse(in);
}

}  // namespace wavestrike::test
