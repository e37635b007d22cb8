#!/bin/bash
# The quasi-static cost table (doc/quasi-static.md): the shipped Augig Brazilian
# and uniaxial scenes under each loading control -- continuous platens at 1000 ...
# 5 mm/s with local damping (the thesis's control), mass scaling, staged loading
# -- with their wall time, BTS, UCS, E and the kinetic energy at the peak.
#   benchmarks/quasi_static.sh [OUTPUT_DIR] [PARALLEL_RUNS]
# Every run is its own process (cfm-solver run ... --set); finished runs are kept,
# so an interrupted table resumes. The table goes to OUTPUT_DIR/table.md.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/output/quasi-static}"
parallel="${2:-1}"
solver="${CFM_SOLVER:-$root/build/cfm-solver}"
[ -x "$solver" ] || { echo "quasi_static.sh: build first (./cfm test or cmake --build build)" >&2; exit 1; }
mkdir -p "$out"

# One case per line: name | scene | platen speed per platen [m/s] | mass scaling |
# stage duration [s] (0: continuous) | unbalanced-force tolerance
cases=( # the longest first, so that parallel runs end together
  "ucs-v30|uniaxial_compression|0.03|1|0|0"
  "ucs-v100|uniaxial_compression|0.1|1|0|0"
  "bts-v10|brazilian_disc|0.01|1|0|0"
  "ucs-staged-10um|uniaxial_compression|0.1|1|1e-4|1e-3"
  "ucs-v300|uniaxial_compression|0.3|1|0|0"
  "bts-v30|brazilian_disc|0.03|1|0|0"
  "bts-v10-ms10|brazilian_disc|0.01|10|0|0"
  "bts-staged-2um|brazilian_disc|0.1|1|2e-5|1e-3"
  "bts-staged-10um|brazilian_disc|0.1|1|1e-4|1e-3"
  "bts-staged-2um-loose|brazilian_disc|0.1|1|2e-5|1e-2"
  "ucs-v1000|uniaxial_compression|1.0|1|0|0"
  "bts-v100|brazilian_disc|0.1|1|0|0"
  "bts-v10-ms100|brazilian_disc|0.01|100|0|0"
  "bts-v300|brazilian_disc|0.3|1|0|0"
  "bts-v1000|brazilian_disc|1.0|1|0|0"
)
if [ -n "${CFM_QS_CASES:-}" ]; then # a subset: CFM_QS_CASES="bts-v100 ucs-v100"
  keep=()
  for c in "${cases[@]}"; do [[ " $CFM_QS_CASES " == *" ${c%%|*} "* ]] && keep+=("$c"); done
  cases=("${keep[@]}")
fi

run_case() {
  IFS='|' read -r name scene v ms stage tol <<<"$1"
  local dir="$out/$name"
  if [ -f "$dir/summary.json" ] && grep -q '"status": "completed"' "$dir/summary.json"; then
    return 0
  fi
  # The scenes are written for 100 mm/s: the end time and the sampling scale with
  # 0.1/v, the 0.2 ms ramp (and the compression scene's 0.3 ms confinement stage)
  # stay.
  local scale end series velocity
  # Faster than 100 mm/s the specimens are stronger and need more travel.
  scale=$(awk "BEGIN{print 0.1/$v * ($v > 0.1 ? 2 : 1)}")
  if [ "$scene" = brazilian_disc ]; then
    end=$(awk "BEGIN{print 3.5e-3*$scale}")
    velocity="$v * min(t / 2e-4, 1)"
    monitors="energy, tool forces, brazilian, failure modes, quasi-static"
  else
    end=$(awk "BEGIN{print 3e-4 + 11.7e-3*$scale}")
    velocity="$v * min(max(t - 3e-4, 0) / 2e-4, 1)"
    monitors="energy, tool forces, boundary forces, compression, failure modes, quasi-static"
  fi
  series=$(awk "BEGIN{print 2e-5*$scale}")
  local args=(run "$root/prm/$scene.prm" --output "$dir" --quiet
    --set "Simulation/End time [s] = $end"
    --set "Tool top_platen/Velocity y [m/s] = -$velocity"
    --set "Tool bottom_platen/Velocity y [m/s] = $velocity"
    --set "Output/Time series interval [s] = $series"
    --set "Output/Field output interval [s] = 0"
    --set "Output/Monitors = $monitors"
    --set "Quasi-static/Mass scaling = $ms")
  if [ "$stage" != 0 ]; then
    args+=(--set "Quasi-static/Loading = staged" --set "Quasi-static/Stage duration [s] = $stage"
      --set "Quasi-static/Unbalanced force tolerance = $tol")
  fi
  echo "quasi_static.sh: $name ($(date +%H:%M:%S))" >&2
  "$solver" "${args[@]}" >"$out/$name.log" 2>&1 || echo "quasi_static.sh: $name failed (see $out/$name.log)" >&2
}
export -f run_case
export out root solver
printf '%s\n' "${cases[@]}" | xargs -d '\n' -P "$parallel" -I{} bash -c 'run_case "$@"' _ {}

# The table: each scene's reference is its slowest continuous run.
python3 - "$out" "${cases[@]}" <<'PY'
import json, os, sys
out, cases = sys.argv[1], [c.split('|') for c in sys.argv[2:]]
rows, ref = [], {}
for name, scene, v, ms, stage, tol in cases:
    p = os.path.join(out, name, 'summary.json')
    if not os.path.exists(p):
        continue
    s = json.load(open(p))
    if 'brazilian' in s:
        b = s['brazilian']; value, E, ke = b['BTS_Pa'] / 1e6, None, b['kinetic_to_external_work_at_peak']
        peak = b['peak_reached']
    else:
        c = s['compression']; value, E, ke = c['peak_axial_stress_Pa'] / 1e6, c.get('youngs_modulus_Pa'), c['kinetic_to_external_work_at_peak']
        peak = c['peak_reached']
    q = s.get('quasi_static', {})
    # Local damping's share of the work at the peak (doc/quasi-static.md: the
    # indicator of the rate effect that the kinetic energy misses).
    import csv
    ts = list(csv.DictReader(open(os.path.join(out, name, 'time_series.csv'))))
    col = 'brazilian_stress_Pa' if 'brazilian' in s else 'axial_stress_Pa'
    at = max(range(len(ts)), key=lambda i: float(ts[i][col]))
    damping = float(ts[at]['damping_dissipated_J']) / float(ts[at]['external_work_J'])
    rows.append(dict(name=name, scene=scene, v=float(v), ms=float(ms), stage=float(stage), tol=tol,
                     wall=s['wall_time_s'], steps=s['steps'], value=value, E=E, ke=ke, peak=peak,
                     err=s['energy_balance_error_max'], guard=q.get('kinetic_to_external_work_max_while_loading'),
                     stages=q.get('stages'), unconv=q.get('unconverged_relaxations'), damping=damping))
for r in rows:
    if r['stage'] == 0 and r['ms'] == 1:
        if r['scene'] not in ref or r['v'] < ref[r['scene']]['v']:
            ref[r['scene']] = r
lines = []
for scene, label in (('brazilian_disc', 'BTS'), ('uniaxial_compression', 'UCS')):
    sub = [r for r in rows if r['scene'] == scene]
    if not sub:
        continue
    R = ref.get(scene)
    lines.append(f"\n### {scene} ({label}; reference: the continuous run at {R['v']*1e3:g} mm/s)\n" if R else f"\n### {scene}\n")
    head = f"| control | platen speed [mm/s] | mass scaling | wall [s] | steps | {label} [MPa] | Δ{label} | "
    head += "E [GPa] | ΔE | " if label == 'UCS' else ""
    head += "KE/W at peak | damping/W at peak | energy error max |"
    lines.append(head)
    lines.append('|' + ' --- |' * (head.count('|') - 1))
    for r in sub:
        ctrl = 'continuous' if r['stage'] == 0 else f"staged {r['stage']*r['v']*1e6:g} µm/stage, tol {r['tol']} ({r['stages']} stages, {r['unconv']} unconverged)"
        d = (r['value'] / R['value'] - 1) * 100 if R else 0
        line = f"| {ctrl} | {r['v']*1e3:g} | {r['ms']:g} | {r['wall']:.0f} | {r['steps']} | {r['value']:.2f}{'' if r['peak'] else ' (no peak)'} | {d:+.1f} % | "
        if label == 'UCS':
            dE = (r['E'] / R['E'] - 1) * 100 if R and r['E'] and R['E'] else 0
            line += f"{(r['E'] or 0)/1e9:.2f} | {dE:+.1f} % | "
        line += f"{r['ke']:.1e} | {r['damping']:.3f} | {r['err']:.1e} |"
        lines.append(line)
open(os.path.join(out, 'table.md'), 'w').write('\n'.join(lines) + '\n')
print('\n'.join(lines))
PY
