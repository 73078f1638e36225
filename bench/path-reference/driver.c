/* PATH 5.2 reference timing for gne's racing/straight_n10_cold MCP.
 * F and J come from CasADi-generated C (kkt.c); problem data from data.h (both written by gen.py).
 * The PATH structs below are written from the documented C API layout
 * (Types.h / MCP_Interface.h / Output_Interface.h); no PATH header is used.
 *
 * usage: driver solve <optfile|-> <cold|star> <reps>
 *        driver evals <batches> <calls-per-batch>
 * PATHBENCH_ECHO=1 copies PATH's log to stderr; PATHBENCH_TRACE=1 traces the
 * callbacks; PATHBENCH_WARMUP_S sets the warm-up (default 1 s).
 * Prints one JSON object on stdout.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>
#include "kkt.h"
#include "data.h"

/* ---- PATH C API (layouts as in the PATH 5 headers) ---------------------- */
typedef int Boolean;            /* Types.h: #define Boolean int */
typedef struct {
  double residual, distance, steplength, total_time, basis_time, maximum_distance;
  int major_iterations, minor_iterations, crash_iterations, function_evaluations,
      jacobian_evaluations, gradient_steps, restarts, generate_output, generated_output;
  Boolean forward, backtrace, gradient, use_start, use_basics, used_start, used_basics;
} Information;

typedef struct {
  void *output_data;
  void (*print)(void *data, int mode, char *buf);
  void (*flush)(void *data, int mode);
} Output_Interface;

typedef struct {
  void *interface_data;
  void (*problem_size)(void *id, int *n, int *nnz);
  void (*bounds)(void *id, int n, double *z, double *lb, double *ub);
  int (*function_evaluation)(void *id, int n, double *z, double *f);
  int (*jacobian_evaluation)(void *id, int n, double *z, int wantf, double *f,
                             int *nnz, int *col, int *len, int *row, double *data);
  void *hessian_evaluation;     /* present in the GAMS builds; NULL */
  void (*start)(void *id);
  void (*finish)(void *id, double *z);
  void (*variable_name)(void *id, int var, char *buf, int buf_size);
  void (*constraint_name)(void *id, int con, char *buf, int buf_size);
  void (*basis)(void *id, int size, int *basis);
  void *spare[8];               /* slack: all remaining slots NULL */
} MCP_Interface;

typedef struct MCP MCP;
typedef struct Options_Interface Options_Interface;
extern void Output_SetInterface(Output_Interface *);
extern int Path_CheckLicense(int n, int nnz);
extern MCP *MCP_Create(int n, int nnz);
extern void MCP_Destroy(MCP *);
extern void MCP_SetInterface(MCP *, MCP_Interface *);
extern void MCP_Jacobian_Structure_Constant(MCP *, Boolean);
extern void MCP_Jacobian_Data_Contiguous(MCP *, Boolean);
extern double *MCP_GetX(MCP *);
extern int Path_Solve(MCP *, Information *);
extern Options_Interface *Options_Create(void);
extern void Options_Destroy(Options_Interface *);
extern void Path_AddOptions(Options_Interface *);
extern void Options_Default(Options_Interface *);
extern void Options_Read(Options_Interface *, const char *);
extern const char *Path_Version(void);

static const char *TERM[] = {"?", "Solved", "NoProgress", "MajorIterationLimit",
  "MinorIterationLimit", "TimeLimit", "UserInterrupt", "BoundError", "DomainError",
  "Infeasible", "Error", "Reduced", "LicenseError", "OK"};

/* ---- output: PATH's log is dropped (counted), or echoed on request ------- */
static long out_chars; static int echo_on = -1;
static void out_print(void *d, int mode, char *buf) {
  (void)d; (void)mode; out_chars += (long)strlen(buf);
  if (echo_on < 0) echo_on = getenv("PATHBENCH_ECHO") != NULL;
  if (echo_on) fputs(buf, stderr);
}
static void out_flush(void *d, int mode) { (void)d; (void)mode; }

/* ---- CasADi evaluation --------------------------------------------------- */
static casadi_int *iw; static double *w; static double Jbuf[NNZ];
static const double *z_start; static long n_f, n_j, n_jf;
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }

static void evalF(const double *z, double *f) { const double *a[1] = {z}; double *r[1] = {f}; kktF(a, r, iw, w, 0); }
static void evalJ(const double *z, double *jd) { const double *a[1] = {z}; double *r[1] = {jd}; kktJ(a, r, iw, w, 0); }
static void evalFJ(const double *z, double *f, double *jd) { const double *a[1] = {z}; double *r[2] = {f, jd}; kktFJ(a, r, iw, w, 0); }

static void cb_size(void *id, int *n, int *nnz) { (void)id; *n = NVAR; *nnz = NNZ; }
static void cb_bounds(void *id, int n, double *z, double *lb, double *ub) {
  (void)id; for (int i = 0; i < n; i++) { z[i] = z_start[i]; lb[i] = LB[i]; ub[i] = UB[i]; }
}
static int trace_on = -1; static double trace_prev[NVAR];
static void trace(const char *what, int wantf, const double *z) {
  if (trace_on < 0) trace_on = getenv("PATHBENCH_TRACE") != NULL;
  if (!trace_on) return;
  double d = 0, ds = 0; for (int i = 0; i < NVAR; i++) { double e = fabs(z[i] - trace_prev[i]); if (e > d) d = e; e = fabs(z[i] - Z_STAR[i]); if (e > ds) ds = e; }
  fprintf(stderr, "[trace] %s wantf=%d |z-z_prev|=%.3e |z-z_star|=%.3e\n", what, wantf, d, ds);
  memcpy(trace_prev, z, sizeof trace_prev);
}
static int cb_F(void *id, int n, double *z, double *f) { (void)id; (void)n; n_f++; trace("F", 0, z); evalF(z, f); return 0; }
static int cb_J(void *id, int n, double *z, int wantf, double *f, int *nnz, int *col, int *len, int *row, double *data) {
  (void)id;
  n_j++; trace("J", wantf, z);
  if (wantf) { n_jf++; evalFJ(z, f, data); } else evalJ(z, data);   /* data is contiguous, CSC order */
  for (int c = 0; c < n; c++) { col[c] = COLIND0[c] + 1; len[c] = COLIND0[c + 1] - COLIND0[c]; }
  for (int k = 0; k < NNZ; k++) row[k] = ROW0[k] + 1;
  *nnz = NNZ;
  return 0;
}

static MCP_Interface iface = {NULL, cb_size, cb_bounds, cb_F, cb_J, NULL, NULL, NULL, NULL, NULL, NULL, {0}};
static Output_Interface oiface = {NULL, out_print, out_flush};

static int cmpd(const void *a, const void *b) { double x = *(const double *)a, y = *(const double *)b; return (x > y) - (x < y); }
static double median(double *t, int n) { qsort(t, n, sizeof *t, cmpd); return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]); }

static double natres(const double *z) {
  double f[NVAR], r = 0; evalF(z, f);
  for (int i = 0; i < NVAR; i++) { double p = z[i] - f[i]; if (p < LB[i]) p = LB[i]; if (p > UB[i]) p = UB[i]; double e = fabs(z[i] - p); if (e > r) r = e; }
  return r;
}

typedef struct { int term; Information info; double t_solve, t_total, maxdz, natres; long nf, nj, njf; } Run;

static Run solve_once(void) {
  Run R; memset(&R, 0, sizeof R);
  n_f = n_j = n_jf = 0; out_chars = 0;
  double t0 = now();
  MCP *m = MCP_Create(NVAR, NNZ);
  MCP_Jacobian_Structure_Constant(m, 1);
  MCP_Jacobian_Data_Contiguous(m, 1);
  MCP_SetInterface(m, &iface);
  memset(&R.info, 0, sizeof R.info);
  R.info.generate_output = 0;
  R.info.use_start = 1; R.info.use_basics = 0;
  double t1 = now();
  R.term = Path_Solve(m, &R.info);
  double t2 = now();
  double *x = MCP_GetX(m), z[NVAR];
  for (int i = 0; i < NVAR; i++) { z[i] = x[i]; double e = fabs(x[i] - Z_STAR[i]); if (e > R.maxdz) R.maxdz = e; }
  MCP_Destroy(m);
  double t3 = now();
  R.t_solve = t2 - t1; R.t_total = t3 - t0; R.nf = n_f; R.nj = n_j; R.njf = n_jf;
  R.natres = natres(z);
  return R;
}

static void json_escape(const char *s) {
  for (; *s; s++) { if (*s == '"' || *s == '\\') printf("\\%c", *s); else if (*s == '\n') printf("\\n"); else if ((unsigned char)*s < 32) printf(" "); else putchar(*s); }
}

int main(int argc, char **argv) {
  casadi_int a, r, ni, nw, ni_max = 0, nw_max = 0;
  kktF_work(&a, &r, &ni, &nw); if (ni > ni_max) ni_max = ni; if (nw > nw_max) nw_max = nw;
  kktJ_work(&a, &r, &ni, &nw); if (ni > ni_max) ni_max = ni; if (nw > nw_max) nw_max = nw;
  kktFJ_work(&a, &r, &ni, &nw); if (ni > ni_max) ni_max = ni; if (nw > nw_max) nw_max = nw;
  iw = malloc(sizeof(casadi_int) * (ni_max + 1)); w = malloc(sizeof(double) * (nw_max + 1));
  if (argc < 2) { fprintf(stderr, "usage: see source\n"); return 2; }

  if (!strcmp(argv[1], "evals")) {
    int batches = argc > 2 ? atoi(argv[2]) : 21, calls = argc > 3 ? atoi(argv[3]) : 2000;
    if (batches < 1 || calls < 1) { fprintf(stderr, "batches and calls must be at least 1\n"); return 2; }
    double z[NVAR], f[NVAR], *tf = malloc(sizeof(double) * batches), *tj = malloc(sizeof(double) * batches),
           *tfj = malloc(sizeof(double) * batches), *tfpj = malloc(sizeof(double) * batches), sink = 0;
    memcpy(z, Z_COLD, sizeof z);
    for (double tw0 = now(); now() - tw0 < 1.0;) { evalF(z, f); evalJ(z, Jbuf); sink += f[0]; }   /* 1 s warm-up */
    for (int b = 0; b < batches; b++) {
      double t0 = now(); for (int q = 0; q < calls; q++) { evalF(z, f); sink += f[q % NVAR]; } tf[b] = (now() - t0) / calls * 1e6;
      t0 = now(); for (int q = 0; q < calls; q++) { evalJ(z, Jbuf); sink += Jbuf[q % NNZ]; } tj[b] = (now() - t0) / calls * 1e6;
      t0 = now(); for (int q = 0; q < calls; q++) { evalFJ(z, f, Jbuf); sink += Jbuf[q % NNZ]; } tfj[b] = (now() - t0) / calls * 1e6;
      t0 = now(); for (int q = 0; q < calls; q++) { evalF(z, f); evalJ(z, Jbuf); sink += Jbuf[q % NNZ]; } tfpj[b] = (now() - t0) / calls * 1e6;
    }
    printf("{\"point\":\"z_cold\",\"batches\":%d,\"calls_per_batch\":%d,\"F_us\":%.4f,\"J_us\":%.4f,"
           "\"FJ_combined_us\":%.4f,\"F_then_J_us\":%.4f,\"nan_seen\":%g}\n",
           batches, calls, median(tf, batches), median(tj, batches), median(tfj, batches), median(tfpj, batches), sink != sink ? 1.0 : 0.0);
    return 0;
  }

  Output_SetInterface(&oiface);
  int lic = Path_CheckLicense(NVAR, NNZ);
  Options_Interface *o = Options_Create();
  Path_AddOptions(o);
  Options_Default(o);
  const char *optfile = argc > 2 ? argv[2] : "-";
  if (strcmp(optfile, "-")) Options_Read(o, optfile);

  if (!strcmp(argv[1], "solve")) {
    const char *which = argc > 3 ? argv[3] : "cold"; int reps = argc > 4 ? atoi(argv[4]) : 21;
    if (reps < 1) { fprintf(stderr, "reps must be at least 1\n"); return 2; }
    z_start = !strcmp(which, "star") ? Z_STAR : Z_COLD;
    /* warm-up, not in the statistics: at least one solve and at least WARMUP seconds of solves
       (from an idle CPU the first ~second runs ~35% slower on this VM: clock ramp-up) */
    double warmup_s = getenv("PATHBENCH_WARMUP_S") ? atof(getenv("PATHBENCH_WARMUP_S")) : 1.0;
    Run warm = solve_once(); int n_warm = 1;
    for (double tw0 = now(); now() - tw0 < warmup_s; n_warm++) warm = solve_once();
    double *ts = malloc(sizeof(double) * reps), *tt = malloc(sizeof(double) * reps), tmin = 1e9, tmax = 0;
    int same = 1; Run last = warm;
    for (int q = 0; q < reps; q++) {
      Run R = solve_once(); ts[q] = R.t_solve * 1e6; tt[q] = R.t_total * 1e6;
      if (ts[q] < tmin) tmin = ts[q];
      if (ts[q] > tmax) tmax = ts[q];
      if (R.term != warm.term || R.info.major_iterations != warm.info.major_iterations || R.nf != warm.nf || R.nj != warm.nj || R.maxdz != warm.maxdz) same = 0;
      last = R;
    }
    Information *I = &last.info;
    printf("{\"start\":\"z_%s\",\"options_file\":\"", which);
    json_escape(optfile);
    printf("\",\"license_check\":%d,\"path_version\":\"", lic);
    json_escape(Path_Version());
    printf("\",\"termination_code\":%d,\"termination\":\"MCP_%s\",\"major_iterations\":%d,\"minor_iterations\":%d,"
           "\"crash_iterations\":%d,\"gradient_steps\":%d,\"restarts\":%d,"
           "\"path_function_evaluations\":%d,\"path_jacobian_evaluations\":%d,"
           "\"callback_F_calls\":%ld,\"callback_J_calls\":%ld,\"callback_J_calls_with_F\":%ld,"
           "\"path_residual\":%.6e,\"natural_residual_inf\":%.6e,\"max_abs_z_minus_z_star\":%.6e,"
           "\"used_start\":%d,\"warmup_solves\":%d,\"reps\":%d,\"all_reps_identical\":%s,"
           "\"path_solve_median_us\":%.2f,\"path_solve_min_us\":%.2f,\"path_solve_max_us\":%.2f,"
           "\"create_solve_destroy_median_us\":%.2f,\"path_internal_total_time_s\":%.6g,\"path_internal_basis_time_s\":%.6g,\"output_chars_last_solve\":%ld}\n",
           last.term, (last.term >= 1 && last.term <= 13) ? TERM[last.term] : "?", I->major_iterations, I->minor_iterations,
           I->crash_iterations, I->gradient_steps, I->restarts,
           I->function_evaluations, I->jacobian_evaluations, last.nf, last.nj, last.njf,
           I->residual, last.natres, last.maxdz, I->used_start, n_warm, reps, same ? "true" : "false",
           median(ts, reps), tmin, tmax, median(tt, reps), I->total_time, I->basis_time, out_chars);
    Options_Destroy(o);
    return 0;
  }
  fprintf(stderr, "unknown mode %s\n", argv[1]);
  return 2;
}
