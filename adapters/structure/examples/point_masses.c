/* wavestrike-c-example: the minimal structure back end in C, through backend.h (issue 14). Its interface
 * nodes are free point masses on a line, moved by the held interface forces and gravity with velocity
 * Verlet (kick, drift, kick: exact for a force constant over a window). Everything else (command line,
 * coupling, restart names, --check) is the runner's.
 *
 *   structure:
 *     backend: c_example
 *     c_example:
 *       dim: 2                  # 2 or 3
 *       nodes: 3                # ids 1, 2, ...
 *       origin: [0.0, 1.0]      # first node, m
 *       spacing: [0.1, 0.0]     # m
 *       velocity: [0.0, 0.0]    # initial, m/s
 *       mass: 2.0               # per node, kg (2D: kg per metre)
 *       gravity: [0.0, -9.81]   # m/s^2
 *       area: 1.0e-2            # tributary area per node, m^2 (2D: m^2 per metre)
 *       dt: 1.0e-4              # the stable step it proposes, s
 *       fail_at: 0.5            # optional: report a solver failure at this time, s (tests)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wavestrike/structure/backend.h"

enum { MAX_DIM = 3 };

typedef struct {
  int dim;
  long long nodes;
  double origin[MAX_DIM], spacing[MAX_DIM], velocity[MAX_DIM], gravity[MAX_DIM];
  double mass, area, dt, fail_at;
} Params;

typedef struct {
  Params p;
  double *x, *v;
  int64_t ticks;
  int relaxing;
  double work, kinetic;
} State;

static const char* const kSection = "structure.c_example";

static int load(const char* case_file, Params* p, char* reason) {
  static const char* const keys[] = {"dim", "nodes", "origin", "spacing", "velocity", "mass",
                                     "gravity", "area", "dt", "fail_at"};
  long long dim = 0;
  memset(p, 0, sizeof *p);
  p->nodes = 1;
  p->area = 1.0e-2;
  p->fail_at = -1.0;
  if (ws_case_allow_keys(case_file, kSection, keys, sizeof keys / sizeof keys[0], reason) ||
      ws_case_integer(case_file, kSection, "dim", 2, 3, 1, &dim, reason))
    return WS_BAD_INPUT;
  p->dim = (int)dim;
  if (ws_case_integer(case_file, kSection, "nodes", 1, 10000000, 0, &p->nodes, reason) ||
      ws_case_reals(case_file, kSection, "origin", (size_t)p->dim, 1, p->origin, reason) ||
      ws_case_reals(case_file, kSection, "spacing", (size_t)p->dim, 0, p->spacing, reason) ||
      ws_case_reals(case_file, kSection, "velocity", (size_t)p->dim, 0, p->velocity, reason) ||
      ws_case_reals(case_file, kSection, "gravity", (size_t)p->dim, 0, p->gravity, reason) ||
      ws_case_real(case_file, kSection, "mass", 1e-300, 1e300, 1, &p->mass, reason) ||
      ws_case_real(case_file, kSection, "area", 1e-300, 1e300, 0, &p->area, reason) ||
      ws_case_real(case_file, kSection, "dt", 1e-300, 1e300, 1, &p->dt, reason) ||
      ws_case_real(case_file, kSection, "fail_at", 1e-300, 1e300, 0, &p->fail_at, reason))
    return WS_BAD_INPUT;
  return WS_OK;
}

static int check(const char* case_file, char* reason) {
  Params p;
  if (load(case_file, &p, reason)) return WS_BAD_INPUT;
  snprintf(reason, WS_REASON_SIZE, "c_example (%dD): %lld point masses of %g kg", p.dim, p.nodes, p.mass);
  return WS_OK;
}

static void initial_velocities(State* s) {
  for (long long i = 0; i < s->p.nodes; ++i)
    for (int d = 0; d < s->p.dim; ++d) s->v[i * s->p.dim + d] = s->p.velocity[d];
}

static int create(const ws_run_context* ctx, void** state, char* reason) {
  State* s = calloc(1, sizeof *s);
  if (!s) return snprintf(reason, WS_REASON_SIZE, "out of memory"), WS_FAILED;
  *state = s;
  if (load(ctx->case_file, &s->p, reason)) return WS_BAD_INPUT;
  if (ctx->rank == 0 && ws_make_dir(ctx->out_dir, reason)) return WS_FAILED;
  const size_t n = (size_t)s->p.nodes * (size_t)s->p.dim;
  s->x = malloc(n * sizeof(double));
  s->v = malloc(n * sizeof(double));
  if (!s->x || !s->v) return snprintf(reason, WS_REASON_SIZE, "out of memory"), WS_FAILED;
  for (long long i = 0; i < s->p.nodes; ++i)
    for (int d = 0; d < s->p.dim; ++d) s->x[i * s->p.dim + d] = s->p.origin[d] + (double)i * s->p.spacing[d];
  initial_velocities(s);
  return WS_OK;
}

static void destroy(void* state) {
  State* s = state;
  if (!s) return;
  free(s->x);
  free(s->v);
  free(s);
}

static int interface_size(void* state, int* dim, size_t* count, char* reason) {
  const State* s = state;
  (void)reason;
  *dim = s->p.dim;
  *count = (size_t)s->p.nodes;
  return WS_OK;
}

static int interface_nodes(void* state, int64_t* ids, double* positions, double* areas, char* reason) {
  const State* s = state;
  (void)reason;
  for (long long i = 0; i < s->p.nodes; ++i) {
    ids[i] = i + 1;
    areas[i] = s->p.area;
  }
  memcpy(positions, s->x, (size_t)s->p.nodes * (size_t)s->p.dim * sizeof(double));
  return WS_OK;
}

/* Restart file: a header (magic, dim, nodes, ticks, relaxing), then work, x and v as raw doubles. */
static int write_restart(void* state, const char* file, char* reason) {
  const State* s = state;
  const size_t n = (size_t)s->p.nodes * (size_t)s->p.dim;
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s.tmp", file);
  FILE* f = fopen(tmp, "wb");
  if (!f) return snprintf(reason, WS_REASON_SIZE, "%s: cannot write", tmp), WS_FAILED;
  const int64_t head[5] = {0x57534350, s->p.dim, s->p.nodes, s->ticks, s->relaxing};
  int ok = fwrite(head, sizeof head, 1, f) == 1 && fwrite(&s->work, sizeof(double), 1, f) == 1 &&
           fwrite(s->x, sizeof(double), n, f) == n && fwrite(s->v, sizeof(double), n, f) == n;
  ok = fclose(f) == 0 && ok;
  if (!ok || rename(tmp, file) != 0) return snprintf(reason, WS_REASON_SIZE, "%s: write failed", file), WS_FAILED;
  return WS_OK;
}

static int read_restart(void* state, const char* file, int* phase, char* reason) {
  State* s = state;
  const size_t n = (size_t)s->p.nodes * (size_t)s->p.dim;
  FILE* f = fopen(file, "rb");
  if (!f) return snprintf(reason, WS_REASON_SIZE, "%s: cannot open", file), WS_FAILED;
  int64_t head[5];
  int ok = fread(head, sizeof head, 1, f) == 1 && head[0] == 0x57534350 && head[1] == s->p.dim && head[2] == s->p.nodes;
  ok = ok && fread(&s->work, sizeof(double), 1, f) == 1 && fread(s->x, sizeof(double), n, f) == n &&
       fread(s->v, sizeof(double), n, f) == n;
  fclose(f);
  if (!ok) return snprintf(reason, WS_REASON_SIZE, "%s: not a restart of this case", file), WS_FAILED;
  s->ticks = head[3];
  s->relaxing = (int)head[4];
  *phase = s->relaxing ? WS_RELAXATION : WS_TRANSIENT;
  return WS_OK;
}

static int set_relaxation(void* state, int on, char* reason) {
  State* s = state;
  (void)reason;
  s->relaxing = on; /* the masses are held during a relaxation */
  if (!on) {
    s->ticks = 0;
    initial_velocities(s);
  }
  return WS_OK;
}

static int stable_time_step(void* state, double* dt, char* reason) {
  (void)reason;
  *dt = ((const State*)state)->p.dt;
  return WS_OK;
}

static int interface_state(void* state, double* positions, double* velocities, char* reason) {
  const State* s = state;
  const size_t n = (size_t)s->p.nodes * (size_t)s->p.dim;
  (void)reason;
  memcpy(positions, s->x, n * sizeof(double));
  memcpy(velocities, s->v, n * sizeof(double));
  return WS_OK;
}

static int advance(void* state, const ws_window* w, const double* force, char* reason) {
  State* s = state;
  const int dim = s->p.dim;
  const size_t n = (size_t)s->p.nodes * (size_t)dim;
  for (int k = 0; k < w->n_sub; ++k) {
    const double h = (double)(w->sub_step_end_ticks[k + 1] - w->sub_step_end_ticks[k]) * WS_TICK_SECONDS;
    if (!s->relaxing)
      for (size_t i = 0; i < n; ++i) {
        const double a = force[i] / s->p.mass + s->p.gravity[i % (size_t)dim];
        const double v_half = s->v[i] + 0.5 * h * a;
        const double dx = h * v_half;
        s->work += force[i] * dx;
        s->x[i] += dx;
        s->v[i] = v_half + 0.5 * h * a;
      }
    s->ticks = w->sub_step_end_ticks[k + 1];
    if (s->p.fail_at > 0 && !s->relaxing && (double)s->ticks * WS_TICK_SECONDS >= s->p.fail_at)
      return snprintf(reason, WS_REASON_SIZE, "t = %g s: the point-mass solver failed as the case asked (fail_at)",
                      (double)s->ticks * WS_TICK_SECONDS),
             WS_FAILED;
  }
  return WS_OK;
}

static int64_t time_ticks(void* state) { return ((const State*)state)->ticks; }

static int energies(void* state, double* kinetic, double* internal, double* external_work, double* interface_work) {
  const State* s = state;
  const size_t n = (size_t)s->p.nodes * (size_t)s->p.dim;
  double ke = 0;
  for (size_t i = 0; i < n; ++i) ke += 0.5 * s->p.mass * s->v[i] * s->v[i];
  *kinetic = ke;
  *internal = 0;
  *external_work = NAN;
  *interface_work = s->work;
  return WS_OK;
}

static int summary(void* state, char* json, size_t size, char* reason) {
  const State* s = state;
  (void)reason;
  snprintf(json, size, "{\"program\": \"wavestrike-c-example\", \"status\": \"ok\", \"nodes\": %lld, \"t_end_s\": %.17g}",
           s->p.nodes, (double)s->ticks * WS_TICK_SECONDS);
  return WS_OK;
}

int main(int argc, char** argv) {
  const ws_backend_ops ops = {check,         create,        destroy,         interface_size, interface_nodes,
                              read_restart,  write_restart, set_relaxation,  stable_time_step, interface_state,
                              advance,       time_ticks,    energies,        NULL,           summary};
  return ws_run_backend(argc, argv, "wavestrike-c-example", &ops);
}
