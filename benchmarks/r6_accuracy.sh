#!/bin/bash
# Run time against error for the dynamic crack of R6 (issue 10 item 9,
# doc/performance.md): the pre-strained PMMA strip of prm/pmma_strip.prm at
# W = 7571 N/m on structured meshes of N = 4, 6, 8, 11 and 14 squares per mm
# (14 is the thesis's mesh), with the RI law (whose answer is known: just below
# c_R) and RD-F1 (the thesis's 670 m/s), one run per case and process; then the
# pre-stressed start on N = 4 and 8, static (one Cholesky solve) against damped
# relaxation at two tolerances: wall time against the stored energy's difference
# from the static state's.
#   benchmarks/r6_accuracy.sh [OUTPUT_DIR] [PARALLEL_RUNS]
# Finished runs are kept (an interrupted table resumes); the table goes to
# OUTPUT_DIR/table.md. Time it alone on the machine: the wall times are the result.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/output/r6-accuracy}"
parallel="${2:-1}"
solver="${CFM_SOLVER:-$root/build/cfm-solver}"
[ -x "$solver" ] || { echo "r6_accuracy.sh: build first (./cfm test or cmake --build build)" >&2; exit 1; }
mkdir -p "$out"
scene="$root/prm/pmma_strip.prm"

# name | law | N | initial state | relaxation tolerance | end time [s]
cases=( # the longest first
  "RI-N14|RI|14|static|0|60e-6"
  "RDF-N14|RD-F|14|static|0|60e-6"
  "RI-N11|RI|11|static|0|60e-6"
  "RDF-N11|RD-F|11|static|0|60e-6"
  "RI-N8|RI|8|static|0|60e-6"
  "RDF-N8|RD-F|8|static|0|60e-6"
  "RI-N6|RI|6|static|0|60e-6"
  "RDF-N6|RD-F|6|static|0|60e-6"
  "RI-N4|RI|4|static|0|60e-6"
  "RDF-N4|RD-F|4|static|0|60e-6"
  "start-N8-damped-1e-8|RI|8|damped relaxation|1e-8|1e-9"
  "start-N8-damped-1e-5|RI|8|damped relaxation|1e-5|1e-9"
  "start-N8-static|RI|8|static|0|1e-9"
  "start-N4-damped-1e-8|RI|4|damped relaxation|1e-8|1e-9"
  "start-N4-damped-1e-5|RI|4|damped relaxation|1e-5|1e-9"
  "start-N4-static|RI|4|static|0|1e-9"
)

run_case() {
  IFS='|' read -r name law n start tolerance end <<< "$1"
  local dir="$out/$name"
  [ -f "$dir/summary.json" ] && return 0
  local extra=()
  [ "$tolerance" != 0 ] && extra+=(--set "Initial state/Relaxation tolerance = $tolerance")
  "$solver" run "$scene" --output "$dir.tmp" --quiet \
    --set "Interface upper-lower/Law = $law" \
    --set "Mesh/Geometry parameters = N = $n, Structured = 1" \
    --set "Initial state/Type = $start" \
    --set "Simulation/End time [s] = $end" \
    --set "Output/Write fields = false" "${extra[@]}" > "$out/$name.log" 2>&1 &&
    rm -rf "$dir" && mv "$dir.tmp" "$dir"
}

running=0
for c in "${cases[@]}"; do
  run_case "$c" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true

python3 - "$out" <<'PY'
import json, math, os, sys
out = sys.argv[1]
def load(name):
    f = os.path.join(out, name, "summary.json")
    return json.load(open(f)) if os.path.exists(f) else None
# c_R from the plane-stress Rayleigh equation of PMMA (as tests/scenes/pmma_strip_ri.sh)
E, nu, rho = 3.09e9, 0.35, 1180.0
cL = math.sqrt(E / (rho * (1 - nu * nu))); cS = math.sqrt(E / (2 * (1 + nu) * rho)); k = (cS / cL) ** 2
f = lambda x: (2 - x) ** 2 - 4 * math.sqrt(1 - x) * math.sqrt(1 - k * x)
lo, hi = 0.5, 0.999
for _ in range(200):
    mid = 0.5 * (lo + hi); lo, hi = (mid, hi) if f(lo) * f(mid) > 0 else (lo, mid)
cR = cS * math.sqrt(0.5 * (lo + hi))
thesis = {"RI": 916.0, "RDF": 670.0}
lines = ["| law | N | cells | wall [s] | steps | v_cr [m/s] | vs finest | vs thesis | crack [mm] | balance |",
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
for law in ("RI", "RDF"):
    finest = load(law + "-N14")
    v14 = finest["crack"]["steady_speed_m_s"] if finest else float("nan")
    for n in (4, 6, 8, 11, 14):
        s = load("%s-N%d" % (law, n))
        if not s:
            continue
        c = s["crack"]; v = c["steady_speed_m_s"]
        lines.append("| %s | %d | %d | %.1f | %d | %.0f | %+.1f %% | %+.1f %% | %.1f | %.1e |" % (
            law, n, s["mesh"]["cells"], s["wall_time_s"], s["steps"], v,
            100 * (v / v14 - 1), 100 * (v / thesis[law] - 1), 1e3 * c["final_length_m"],
            s["energy_balance_error_max"]))
lines += ["", "c_R = %.1f m/s (plane stress)." % cR, "",
          "| start | N | wall [s] | steps | stored [J] | vs static |",
          "| --- | --- | --- | --- | --- | --- |"]
for n in (4, 8):
    static = load("start-N%d-static" % n)
    ref = static["initial_state"]["stored_energy_J"] if static else float("nan")
    for kind in ("static", "damped-1e-5", "damped-1e-8"):
        s = load("start-N%d-%s" % (n, kind))
        if not s:
            continue
        i = s["initial_state"]
        lines.append("| %s | %d | %.2f | %d | %.6e | %.1e |" % (
            kind, n, i["wall_time_s"], i["relaxation_steps"], i["stored_energy_J"],
            abs(i["stored_energy_J"] / ref - 1)))
open(os.path.join(out, "table.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
