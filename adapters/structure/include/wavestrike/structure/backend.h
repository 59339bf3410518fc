/* The structure back-end seam in C (issue 14): the same contract as backend.hpp, as a table of
 * functions a C (or, through ISO_C_BINDING, Fortran) program fills and hands to ws_run_backend(), which
 * is the C++ runner itself (command line, coupling loop, restart names, --check, failures). Minimal
 * example: adapters/structure/examples/point_masses.c; how to add a back end: adapters/structure/README.md.
 *
 * Every callback returns WS_OK (0) on success. On a failure it returns WS_FAILED (a solver failure: the
 * job stops naming the reason) or WS_BAD_INPUT (check/create: bad case file, exit 2) and writes a
 * NUL-terminated reason of at most WS_REASON_SIZE bytes into `reason`. `state` is the pointer create()
 * made; the runner never looks into it.
 *
 * Units SI; node arrays node-major, dim values per node (x0 y0 [z0] x1 ...), in the order of the ids;
 * 2D per metre of out-of-plane width. Time: SimClock ticks (WS_TICK_SECONDS each) on the phase clock. */
#ifndef WAVESTRIKE_STRUCTURE_BACKEND_H
#define WAVESTRIKE_STRUCTURE_BACKEND_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { WS_OK = 0, WS_FAILED = 1, WS_BAD_INPUT = 2 };
enum { WS_RELAXATION = 0, WS_TRANSIENT = 1 };
#define WS_REASON_SIZE 1024
#define WS_TICK_SECONDS 1.0e-12

/* One coupling window (backend.hpp: Window). Sub-step k (0 <= k < n_sub) runs from
 * sub_step_end_ticks[k] to sub_step_end_ticks[k + 1]; [0] = t_ticks, [n_sub] = t_ticks + dt_ticks. */
typedef struct ws_window {
  int64_t index;
  int phase; /* WS_RELAXATION or WS_TRANSIENT */
  int64_t t_ticks, dt_ticks;
  int n_sub;
  const int64_t* sub_step_end_ticks; /* n_sub + 1 values, valid during the call */
  int write_output, write_restart, ends_phase, ends_run;
} ws_window;

typedef struct ws_run_context {
  const char* case_file;
  const char* out_dir; /* create() makes it */
  const char* restart; /* "" or the file read_restart() will get */
  int rank, size, threads;
} ws_run_context;

typedef struct ws_backend_ops {
  /* --check (no MPI): validate the case; on success write one line for the user into `reason`. */
  int (*check)(const char* case_file, char* reason);
  int (*create)(const ws_run_context* ctx, void** state, char* reason);
  void (*destroy)(void* state); /* may be NULL */
  /* The interface nodes: their dimension (2 or 3) and count, then ids, positions (m) and tributary
   * areas (m^2; 2D m^2 per metre) into arrays of count, count * dim and count values. */
  int (*interface_size)(void* state, int* dim, size_t* count, char* reason);
  int (*interface_nodes)(void* state, int64_t* ids, double* positions, double* areas, char* reason);
  /* Restart: the whole state to/from `file`; read_restart sets *phase to the phase it was written in. */
  int (*read_restart)(void* state, const char* file, int* phase, char* reason);
  int (*write_restart)(void* state, const char* file, char* reason);
  /* on = 1: dynamic relaxation; on = 0: it ends (velocities to the initial ones, phase clock to 0). */
  int (*set_relaxation)(void* state, int on, char* reason);
  int (*stable_time_step)(void* state, double* dt, char* reason); /* s */
  int (*interface_state)(void* state, double* positions, double* velocities, char* reason);
  /* n_sub sub-steps under the interface forces (N, count * dim values), held constant. */
  int (*advance)(void* state, const ws_window* window, const double* forces, char* reason);
  int64_t (*time_ticks)(void* state); /* the phase clock; after advance: t_ticks + dt_ticks */
  /* Optional (NULL): energies, J; NAN for what the back end does not compute. */
  int (*energies)(void* state, double* kinetic, double* internal, double* external_work, double* interface_work);
  /* Optional (NULL): at output times, the end of the relaxation and of the run. */
  int (*output)(void* state, const ws_window* window, char* reason);
  /* Optional (NULL): the back end's summary, a JSON object as text (at most `size` bytes with the NUL). */
  int (*summary)(void* state, char* json, size_t size, char* reason);
} ws_backend_ops;

/* The whole program: call it from main. Returns the exit code (0 ok, 2 bad input; a failed job stops
 * from inside with exit code 3). `program` names the program in messages. */
int ws_run_backend(int argc, char** argv, const char* program, const ws_backend_ops* ops);

/* Case-file access through the project's validating loader, so that a C back end's errors name the
 * file, the key and the line like every program's: `section` is a dotted path of mappings from the top
 * ("structure.point_masses"). Each returns WS_OK, or WS_BAD_INPUT with the message in `reason`.
 * Optional keys (required = 0) leave *value as it is when absent. */
int ws_case_allow_keys(const char* case_file, const char* section, const char* const* keys, size_t n_keys,
                       char* reason);
int ws_case_real(const char* case_file, const char* section, const char* key, double lo, double hi, int required,
                 double* value, char* reason);
int ws_case_reals(const char* case_file, const char* section, const char* key, size_t n, int required,
                  double* values, char* reason);
int ws_case_integer(const char* case_file, const char* section, const char* key, long long lo, long long hi,
                    int required, long long* value, char* reason);
/* Creates a folder and its parents (0 or WS_FAILED). */
int ws_make_dir(const char* path, char* reason);

#ifdef __cplusplus
}
#endif

#endif
