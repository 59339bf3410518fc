#pragma once
// The wavestrike-fe program: command line, stand-alone run (relaxation, transient, outputs).

namespace wavestrike::fe {

/// `wavestrike-fe CASE.yaml --out DIR [--threads N] [--restart FILE] [--check]`. Returns the exit code:
/// 0 ok, 2 bad input (nothing written), 3 run failed (summary says why; last good output frame on disk).
int run_program(int argc, char** argv);

}  // namespace wavestrike::fe
