#!/bin/bash
# Does the crack speed of a rate-dependent law converge as the time step shrinks?
# (doc/model-notes.md "The step's own rate cannot be integrated at the explicit
# step".) RD-F1 on prm/pmma_strip.prm (Delta = 0.14 mm, 30 us, N squares per mm)
# with `Opening rate relaxation time` fixed at each TAU, at each Safety factor;
# tabulates crack speed +- scatter, the largest strength and what the run's own
# rate check said.
#   benchmarks/r6_step_convergence.sh [OUTPUT_DIR] [N] ["TAUS"] ["SAFETY_FACTORS"]
# e.g. benchmarks/r6_step_convergence.sh output/r6-step 4 "0 4.59e-7" "0.4 0.1 0.025"
# (tau = 4.59e-7 s is what `auto` chooses at N = 4; N = 4 at 0.025 takes ~75 s).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/output/r6-step}"
n="${2:-4}"
taus="${3:-0 4.59e-7}"
factors="${4:-0.4 0.1 0.025}"
solver="${CFM_SOLVER:-$root/build/cfm-solver}"
[ -x "$solver" ] || { echo "r6_step_convergence.sh: build first (./cfm test or cmake --build build)" >&2; exit 1; }
mkdir -p "$out"
table="$out/table.md"
echo "| tau [s] | safety factor | dt [s] | v_cr [m/s] | scatter | largest strength [MPa] | step integrates law | wall [s] |" > "$table"
echo "|---|---|---|---|---|---|---|---|" >> "$table"
for tau in $taus; do
  for f in $factors; do
    dir="$out/N$n-tau$tau-f$f"
    [ -f "$dir/summary.json" ] ||
      "$solver" run "$root/prm/pmma_strip.prm" --quiet --output "$dir" \
        --set "Mesh/Geometry parameters = N = $n, Structured = 1" \
        --set 'Simulation/End time [s] = 30e-6' \
        --set "Interface upper-lower/Opening rate relaxation time [s] = $tau" \
        --set "Simulation/Safety factor = $f" > "$dir.log" 2>&1 || true
    python3 - "$dir/summary.json" "$tau" "$f" >> "$table" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
c = s.get("crack", {})
strength = max(v for k, v in s.get("law_fields", {}).items() if k.startswith("max_strength"))
check = s.get("rate_step_checks", [{}])[0].get("step_integrates_law", "")
print(f"| {sys.argv[2]} | {sys.argv[3]} | {s['time_step_s']:.3g} | {c.get('steady_speed_m_s', float('nan')):.0f} | "
      f"{c.get('speed_scatter_m_s', float('nan')):.0f} | {strength/1e6:.1f} | {check} | {s['wall_time_s']:.1f} |")
PY
  done
done
cat "$table"
