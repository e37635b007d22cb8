#!/usr/bin/env bash
# `cfm law` (issue 10, item 5): one point of a scene's law driven along a path.
#  - the default scene's RI law opened slowly to 20 um (past delta_ut = 3.3 um)
#    fails in tension and dissipates its fracture energy, 20 J/m^2 (the scene's
#    entry), to 1e-9 (the thesis law books the tensile part exactly, Eq 5-11);
#  - the PMMA strip's RD-F opened at 0.5 m/s peaks at t'_c = t_c [1 + (0.5/(2 -
#    0.25 x 0.5))^0.2] (Eq 8-12, computed here) within 0.1 % (the step's size);
#  - bad paths and names are refused with the file, line and what is allowed.
# Usage: law_tool.sh SOLVER SOURCE_DIR
set -u
solver="$1" src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
bad=0
printf 'time_s,opening_m,slip_m\n0,0,0\n2,20e-6,0\n' > "$work/slow.csv"
"$solver" law "$src/prm/slit_plate.prm" --path "$work/slow.csv" --steps 20000 --output "$work/ri" > "$work/ri.log" 2>&1 || { echo "FAIL: ri: $(cat "$work/ri.log")"; exit 1; }
printf 'time_s,opening_m\n0,0\n4e-6,2e-6\n' > "$work/fast.csv"
"$solver" law "$src/prm/pmma_strip.prm" --path "$work/fast.csv" --steps 4000 --output "$work/rdf" > "$work/rdf.log" 2>&1 || { echo "FAIL: rdf: $(cat "$work/rdf.log")"; exit 1; }
python3 - "$work" <<'PY' || bad=1
import csv, math, sys
w = sys.argv[1]
bad = 0
def check(name, ok, text):
    global bad
    print(("ok   " if ok else "FAIL ") + name + ": " + text)
    bad |= not ok
ri = list(csv.DictReader(open(w + "/ri/law_path.csv")))
check("ri_fails", ri[-1]["broken"] == "1", "broken = " + ri[-1]["broken"])
g = float(ri[-1]["dissipated_J_m2"])
check("ri_fracture_energy", abs(g - 20) < 20e-9, f"{g:.12f} J/m^2 vs 20")
rdf = list(csv.DictReader(open(w + "/rdf/law_path.csv")))
peak = max(float(r["normal_traction_Pa"]) for r in rdf)
v = 0.5
expected = 75e6 * (1 + (v / (2 - 0.25 * v)) ** 0.2)
check("rdf_peak", abs(peak / expected - 1) < 1e-3, f"{peak / 1e6:.3f} MPa vs t'_c {expected / 1e6:.3f} MPa")
sys.exit(bad)
PY
printf 'time,opening_m\n0,0\n' > "$work/header.csv"
"$solver" law "$src/prm/slit_plate.prm" --path "$work/header.csv" > "$work/e1" 2>&1 && { echo "FAIL: a path without time_s ran"; bad=1; }
grep -q "needs the columns time_s and opening_m" "$work/e1" && echo "ok   header: $(cat "$work/e1")" || { echo "FAIL header: $(cat "$work/e1")"; bad=1; }
printf 'time_s,opening_m\n0,0\n1,abc\n' > "$work/value.csv"
"$solver" law "$src/prm/slit_plate.prm" --path "$work/value.csv" > "$work/e2" 2>&1 && bad=1
grep -q "line 3: 'abc' is not a number" "$work/e2" && echo "ok   value: $(cat "$work/e2")" || { echo "FAIL value: $(cat "$work/e2")"; bad=1; }
"$solver" law "$src/prm/slit_plate.prm" --path "$work/slow.csv" --interface a-b > "$work/e3" 2>&1 && bad=1
grep -q "has no 'Interface a-b' (it has: rock-rock)" "$work/e3" && echo "ok   name: $(cat "$work/e3")" || { echo "FAIL name: $(cat "$work/e3")"; bad=1; }
exit $bad
