#!/bin/bash
# Which opening rate the rate-dependent laws should see (doc/reproduction/R6.md,
# doc/model-notes.md "Which opening rate"): RD-F1 (and RD-P2) on the pre-strained
# PMMA strip of prm/pmma_strip.prm with `Opening rate relaxation time` tau from 0
# (the step's own rate, Eq 8-3 literally) up, at the loads given, on a structured
# mesh of N squares per mm; tabulates crack speed, the largest strength (t_max),
# the largest final opening (delta_fin), the energy dissipated per crack area over
# W and the capped steps against Table 8-4.
#   benchmarks/r6_rate_measure.sh [OUTPUT_DIR] [N] [PARALLEL_RUNS] [TAUS] [DELTAS_MM] [LAWS]
# e.g. benchmarks/r6_rate_measure.sh output/r6-rate 4 2 "0 1e-8 1e-7 1e-6" "0.14" "RD-F"
# Finished runs are kept; the table goes to OUTPUT_DIR/table.md.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/output/r6-rate}"
n="${2:-4}"
parallel="${3:-2}"
taus="${4:-0 1e-8 3e-8 1e-7 3e-7 1e-6}"
deltas="${5:-0.14}"
laws="${6:-RD-F}"
solver="${CFM_SOLVER:-$root/build/cfm-solver}"
[ -x "$solver" ] || { echo "r6_rate_measure.sh: build first (./cfm test or cmake --build build)" >&2; exit 1; }
mkdir -p "$out"
scene="$root/prm/pmma_strip.prm"

run_case() { # law delta_mm tau
  local law="$1" delta="$2" tau="$3"
  local name="$law-N$n-D$delta-tau$tau" dir
  dir="$out/$name"
  [ -f "$dir/summary.json" ] && return 0
  local rd=9 eta=1.5
  [ "$law" = RD-P ] && rd=5 eta=1.5 # RD-P2 (Table 8-2)
  "$solver" run "$scene" --output "$dir.tmp" --quiet \
    --set "Interface upper-lower/Law = $law" \
    --set "Interface upper-lower/Opening rate reference r_delta [m/s] = $rd" \
    --set "Interface upper-lower/Opening rate exponent eta = $eta" \
    --set "Interface upper-lower/Opening rate relaxation time [s] = $tau" \
    --set "Mesh/Geometry parameters = N = $n, Structured = 1" \
    --set "Boundary top/y = ${delta}e-3" --set "Boundary bottom/y = -${delta}e-3" \
    --set "Output/Write fields = false" > "$out/$name.log" 2>&1 &&
    rm -rf "$dir" && mv "$dir.tmp" "$dir"
}

running=0
for law in $laws; do for d in $deltas; do for tau in $taus; do
  run_case "$law" "$d" "$tau" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then wait -n || true; running=$((running - 1)); fi
done; done; done
wait || true

python3 - "$out" "$n" "$taus" "$deltas" "$laws" <<'PY'
import json, os, sys
out, n, taus, deltas, laws = sys.argv[1], sys.argv[2], sys.argv[3].split(), sys.argv[4].split(), sys.argv[5].split()
E, h = 3.09e9, 0.016
table84 = {0.06: (295, 78.41, 0.037, 1387), 0.08: (463, 85.74, 0.068, 2855), 0.10: (601, 79.27, 0.100, 4022),
           0.12: (654, 89.60, 0.140, 5883), 0.14: (670, 104.28, 0.160, 8094), 0.16: (684, 106.49, 0.195, 10180)}
rows = ["| law | Delta [mm] | W [N/m] | tau [s] | v_cr [m/s] (thesis) | crack [mm] | t_max [MPa] (thesis) "
        "| delta_fin [mm] (thesis) | dissipated/area / W | capped steps | wall [s] |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
for law in laws:
    for d in deltas:
        for tau in taus:
            name = f"{law}-N{n}-D{d}-tau{tau}"
            f = os.path.join(out, name, "summary.json")
            if not os.path.exists(f):
                rows.append(f"| {law} | {d} | | {tau} | (no result: {name}.log) | | | | | | |"); continue
            s = json.load(open(f)); c = s.get("crack", {}); lf = s.get("law_fields", {})
            key = f"[{law} upper-lower]"
            W = 2 * E * (float(d) * 1e-3) ** 2 / h
            th = table84.get(round(float(d), 2), (None,) * 4) if law == "RD-F" else (654, None, None, None)
            fmt = lambda v, ref, k=1, p=0: (f"{v * k:.{p}f}" if v is not None else "-") + (f" ({ref})" if ref else "")
            rows.append("| " + " | ".join([law, d, f"{W:.0f}", tau,
                fmt(c.get("steady_speed_m_s"), th[0]) + f" +- {c.get('speed_scatter_m_s', 0):.0f}",
                f"{c.get('final_length_m', 0) * 1e3:.1f}",
                fmt(lf.get("max_strength" + key), th[1], 1e-6, 1),
                fmt(lf.get("max_max_opening" + key), th[2], 1e3, 3),
                f"{c.get('dissipated_per_crack_area_J_m2', 0) / W:.2f}",
                f"{lf.get('sum_rate_cap_hits' + key, 0):.0f}",
                f"{s.get('wall_time_s', s.get('timing', {}).get('wall_s', 0)):.0f}"]) + " |")
open(os.path.join(out, "table.md"), "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
PY
