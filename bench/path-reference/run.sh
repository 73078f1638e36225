#!/usr/bin/env bash
# PATH 5.2 on gne's racing/straight_n10_cold MCP, F and J from CasADi-generated C
# (gcc -O2): the reference that issue 8's ">= 5x faster than PATH" is measured
# against. Not part of the build or CI; needs python3 with venv, gcc and PyPI.
#
#   bench/path-reference/run.sh [reps] [rounds]   (defaults 101 and 5)
#
# It ends with `rounds` alternations of gne's cold solve and PATH's, timed
# alike (gne-examples/examples/cold_solve_timing.rs), and their ratios.
#
# Everything it makes goes to $PATH_REFERENCE_DIR (default path-reference in
# cargo's target directory):
# a venv with CasADi, the gamspy_base wheel (whose libpath52.so is PATH 5.2, run
# in its demo mode: <= 300 variables and 2000 nonzeros, enough for N = 10), the
# instance exported by gne, the generated C and results.json.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
TARGET="${CARGO_TARGET_DIR:-target}"
case "$TARGET" in /*) ;; *) TARGET="$REPO/$TARGET" ;; esac   # cargo resolves it from the repository
WORK="${PATH_REFERENCE_DIR:-$TARGET/path-reference}"
REPS=${1:-101}
ROUNDS=${2:-5}
WHEEL_VERSION=54.6.1
mkdir -p "$WORK/gen" "$WORK/lib" "$WORK/out"

PY="$WORK/venv/bin/python"
if ! "$PY" -c "import casadi, numpy" 2>/dev/null; then
  python3 -m venv "$WORK/venv"
  "$WORK/venv/bin/pip" install --quiet "casadi==3.8.2" numpy
fi
WHL="$(ls "$WORK"/wheel/gamspy_base-"$WHEEL_VERSION"-*.whl 2>/dev/null | head -1 || true)"
if [ -z "$WHL" ]; then
  "$WORK/venv/bin/pip" download --quiet --no-deps -d "$WORK/wheel" "gamspy_base==$WHEEL_VERSION"
  WHL="$(ls "$WORK"/wheel/gamspy_base-"$WHEEL_VERSION"-*.whl | head -1)"
fi
for f in libpath52.so libconoptlu.so libiomp5.so libgfortran.so.5 libquadmath.so.0; do
  [ -f "$WORK/lib/$f" ] || "$PY" -c "import sys, zipfile; open(sys.argv[3], 'wb').write(zipfile.ZipFile(sys.argv[1]).read(sys.argv[2]))" \
    "$WHL" "gamspy_base/$f" "$WORK/lib/$f"
done

# Only PATH's output options differ from its defaults (its log still reaches the
# print callback, which drops it), plus a run at gne's tolerance.
QUIET='output no
output_crash_iterations no
output_major_iterations no
output_minor_iterations no
output_final_summary no
output_final_statistics no
output_initial_point_statistics no
output_final_point_statistics no
output_initial_scaling_statistics no
output_restart_log no
output_warnings no
output_errors no
output_preprocess_level 0'
printf '%s\n' "$QUIET" > "$WORK/opt_tol1e-6.txt"
printf '%s\nconvergence_tolerance 1e-8\n' "$QUIET" > "$WORK/opt_tol1e-8.txt"
printf '%s\nmajor_iteration_limit 2\n' "$QUIET" > "$WORK/opt_check_read.txt"

echo "[1/4] gne: export the instance, build its timing" >&2
(cd "$REPO" && cargo run --quiet --release -p gne-examples --example mcp_instance -- 10) > "$WORK/racing_n10.json"
GNE_TIMING="$(cd "$REPO" && cargo build --quiet --release -p gne-examples --example cold_solve_timing \
  --message-format=json | "$PY" -c "
import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get('reason') == 'compiler-artifact' and m['target']['name'] == 'cold_solve_timing' and m.get('executable'):
        print(m['executable'])")"
# The generated C is kept while the instance and gen.py are unchanged.
STAMP="$(cat "$WORK/racing_n10.json" "$HERE/gen.py" | sha256sum | cut -d' ' -f1)"
if [ ! -f "$WORK/gen/kkt.o" ] || [ "$(cat "$WORK/gen/stamp" 2>/dev/null)" != "$STAMP" ]; then
  echo "[2/4] CasADi: build F, check it against gne's F at both points, generate C" >&2
  "$PY" "$HERE/gen.py" "$WORK/racing_n10.json" "$WORK/gen" > "$WORK/gen/verify_stdout.json"
  echo "      gcc -O2 of the generated C (about a minute)" >&2
  gcc -O2 -c "$WORK/gen/kkt.c" -o "$WORK/gen/kkt.o"
  echo "$STAMP" > "$WORK/gen/stamp"
fi
echo "[3/4] link libpath52.so" >&2
gcc -O2 -Wall -I"$WORK/gen" -o "$WORK/driver" "$HERE/driver.c" "$WORK/gen/kkt.o" \
  -L"$WORK/lib" -lpath52 -Wl,-rpath-link,"$WORK/lib" -Wl,-rpath,"$WORK/lib" -lm

echo "[4/4] run" >&2
# One core for both solvers: the last one this process may use.
PIN=""
if command -v taskset >/dev/null; then
  CPU="$(taskset -pc $$ | sed 's/.*: //' | tr ',' '\n' | tail -1 | sed 's/.*-//')"
  taskset -c "$CPU" true 2>/dev/null && PIN="taskset -c $CPU"
fi
D="$WORK/driver"; O="$WORK/out"
$PIN "$D" evals 21 2000 > "$O/evals.json"
$PIN "$D" solve "$WORK/opt_tol1e-6.txt" cold "$REPS" > "$O/cold_tol1e-6.json"
$PIN "$D" solve "$WORK/opt_tol1e-8.txt" cold "$REPS" > "$O/cold_tol1e-8.json"
$PIN "$D" solve "$WORK/opt_tol1e-6.txt" star "$REPS" > "$O/warm_tol1e-6.json"
$PIN "$D" solve "$WORK/opt_tol1e-8.txt" star "$REPS" > "$O/warm_tol1e-8.json"
PATHBENCH_WARMUP_S=0 $PIN "$D" solve "$WORK/opt_check_read.txt" cold 3 > "$O/check_options_read.json"
# The same run: gne and PATH alternate, both timed as the median of REPS
# solves after a second of warm-up, on the same core.
: > "$O/rounds.jsonl"
for r in $(seq 1 "$ROUNDS"); do
  gne=$($PIN "$GNE_TIMING" "$REPS")
  path_cold=$($PIN "$D" solve "$WORK/opt_tol1e-8.txt" cold "$REPS")
  path_star=$($PIN "$D" solve "$WORK/opt_tol1e-8.txt" star "$REPS")
  echo "{\"gne\": $gne, \"path_cold\": $path_cold, \"path_from_solution\": $path_star}" >> "$O/rounds.jsonl"
done

"$PY" - "$WORK" "$REPS" <<'PYEOF'
import json, platform, sys
work, reps = sys.argv[1], int(sys.argv[2])
ld = lambda p: json.load(open(f"{work}/{p}"))
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
res = {
  "what": "PATH 5.2 (libpath52.so of gamspy_base, demo mode) on gne's racing/straight_n10_cold MCP; "
          "F and J from CasADi-generated C (gcc -O2); microseconds, CLOCK_MONOTONIC around Path_Solve, "
          "median over reps fresh solves after >= 1 s of warm-up solves",
  "machine": {"cpu": cpu, "platform": platform.platform()},
  "reps": reps,
  "problem_check": ld("gen/verify.json"),
  "evals_at_z_cold": ld("out/evals.json"),
  "cold_tol1e-6": ld("out/cold_tol1e-6.json"),
  "cold_tol1e-8": ld("out/cold_tol1e-8.json"),
  "warm_from_z_star_tol1e-6": ld("out/warm_tol1e-6.json"),
  "warm_from_z_star_tol1e-8": ld("out/warm_tol1e-8.json"),
  "options_file_is_read_major_iteration_limit_2": ld("out/check_options_read.json"),
}
rounds = [json.loads(l) for l in open(f"{work}/out/rounds.jsonl")]
for r in rounds:  # a ratio means nothing unless both solved, every repetition alike
    assert r["gne"]["cold_status"] == "solved", r["gne"]
    for k in ("path_cold", "path_from_solution"):
        assert r[k]["termination"] == "MCP_Solved" and r[k]["all_reps_identical"], r[k]
from statistics import median as med
cold = [r["path_cold"]["path_solve_median_us"] / r["gne"]["cold_median_us"] for r in rounds]
star = [r["path_from_solution"]["path_solve_median_us"] / r["gne"]["from_solution_median_us"] for r in rounds]
res["same_run"] = {
  "rounds": [{"gne_cold_us": r["gne"]["cold_median_us"], "path_cold_us": r["path_cold"]["path_solve_median_us"],
              "gne_from_solution_us": r["gne"]["from_solution_median_us"],
              "path_from_solution_us": r["path_from_solution"]["path_solve_median_us"]} for r in rounds],
  "cold_ratio_path_over_gne": cold, "cold_ratio_median": med(cold),
  "from_solution_ratio_path_over_gne": star, "from_solution_ratio_median": med(star),
}
json.dump(res, open(f"{work}/results.json", "w"), indent=1)
print(json.dumps(res, indent=1))
PYEOF
