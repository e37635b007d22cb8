#!/usr/bin/env bash
# `cfm calibrate` end to end (issue 9, item 7) on CI-sized specimens of ~200
# particles (tests/scenes/calibration/):
#  - small_three_factors.prm (thesis 7.2.2: t_c, c_c, phi_c -> BTS, C, phi; 48
#    design and 9 verification runs): every stage completes and writes its files
#    (report.md, calibration.json, calibrated.prm, envelope.png);
#  - its verification on 3 fresh assemblages reproduces the targets: for BTS, C
#    and phi, |mean - target| <= 3 s/sqrt(n) + 2 r, s the verification's standard
#    deviation (3 s/sqrt(n): the mean's scatter), r the residual standard deviation
#    of the response surface (what the design itself scatters about it), and never
#    more than a gross-error cap. On 200-particle specimens C and phi from two
#    confinements scatter widely between assemblages (about 9 MPa and 19 deg), so
#    their bound is wide and the cap (50 %) is what catches a broken procedure
#    (a factor set into the wrong entry misses by more); the BTS scatters by 1 MPa
#    and is held to its bound (about 17 %) and a 10 % cap;
#  - E comes out within 5 % of the region's 25.8 GPa: the interfaces in series
#    soften it by 0.5 % (1/E_eff = 1/E + 1/(k_t d)), 5 deg platen friction stiffens
#    it by 1.3 % (elastic_uniaxial), the rest is the assemblages' scatter;
#  - started again, it runs nothing (every run is kept) and concludes the same;
#  - a target out of the surfaces' reach stops at step 3 with exit 1 and the
#    reachable range, reusing the same runs;
#  - small_strong_rock.prm (thesis 6.2.4: t_c sweep, then c_c, phi_c), stopped by
#    SIGTERM in its design: step 1's BTS is a straight line in t_c, R^2 > 0.99
#    (thesis Fig 6-6), the check of whether the BTS depends on c_c, phi_c is in
#    the report, the calibration exits 130 with its report 'interrupted', and a
#    new start keeps every run that had finished;
#  - bad input (a range upside down, an interface the scenes lack, an unknown
#    entry, a factor set the procedure does not know) is refused with exit 2
#    before any run, naming the entry.
# Usage: calibrate_small.sh SOLVER DIRECTORY-OF-THE-CALIBRATION-FILES
set -u
solver="$1" plans="$2"
plan="$plans/small_three_factors.prm"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
# A variant of a calibration file in the work directory (its scenes by absolute
# path), changed by a sed expression.
variant() { sed -e "s|set Scene\( *\)= |set Scene\1= $plans/|" -e "$3" "$1" > "$work/$2.prm"; echo "$work/$2.prm"; }
result() { if [ "$2" = 0 ]; then echo "ok   $1: $3"; passed=$((passed + 1)); else echo "FAIL $1: $3"; failed=$((failed + 1)); fi; }

"$solver" calibrate "$plan" --output "$work/cal" > "$work/log" 2>&1
code=$?
result completes $code "exit code $code; $(grep -E '^calibrate: step [13]:' "$work/log" | tr '\n' ' ')"
[ $code = 0 ] || { tail -30 "$work/log"; cat "$work/cal/report.md" 2>/dev/null; }
for f in report.md calibration.json calibrated.prm envelope.png; do
  [ -s "$work/cal/$f" ]
  result "writes_$f" $? "$work/cal/$f"
done

python3 - "$work/cal/calibration.json" <<'PY'
import json, math, sys
c = json.load(open(sys.argv[1]))
bad = 0
v = c["verification"]
# The residual standard deviation of each response surface, from the report.
resid = {}
for line in open(sys.argv[1].replace("calibration.json", "report.md")):
    cells = [x.strip() for x in line.split("|")]
    if len(cells) > 3 and cells[1] in ("C", "phi", "BTS"):
        try:
            resid[cells[1]] = float(cells[-2])
        except ValueError:
            pass
for key, surface in (("BTS", "BTS"), ("C", "C"), ("φ", "phi")):
    p = v[key]
    s = p["std"] if p["std"] is not None else 0.0
    r = resid[surface]
    cap = (0.10 if key == "BTS" else 0.50) * abs(p["target"])
    bound = min(3 * s / math.sqrt(3) + 2 * r, cap)
    err = abs(p["mean"] - p["target"])
    print(f"{key}: mean {p['mean']:.4g} target {p['target']:.4g} (std {s:.3g}, surface residual {r:.3g}):"
          f" |error| {err:.3g} <= {bound:.3g}")
    bad |= not err <= bound
E = v["E"]
print(f"E: {E['mean']:.4g} GPa against 25.8 ({100 * (E['mean'] / 25.8 - 1):+.2f} %)")
bad |= not abs(E["mean"] / 25.8 - 1) < 0.05
sys.exit(bad)
PY
result reproduces_targets $? "the verification against the targets (above)"

cp "$work/cal/calibration.json" "$work/first.json"
"$solver" calibrate "$plan" --output "$work/cal" > "$work/log2" 2>&1
code=$?
stages=$(grep -cE "^calibrate: step [0-9], [a-z_ ]+: [0-9]+ runs" "$work/log2")
kept=$(grep -c "done before, kept), 0 at a time" "$work/log2")
[ $code = 0 ] && [ "$stages" -ge 2 ] && [ "$kept" = "$stages" ] && cmp -s "$work/first.json" "$work/cal/calibration.json"
result resumes $? "exit $code, $kept of $stages stages kept every run, the same calibration.json"

# A target no design point comes near: step 3 says so, from the same runs.
mkdir -p "$work/far" && cp -r "$work/cal/runs" "$work/far/"
"$solver" calibrate "$(variant "$plan" far 's/set Cohesion \[MPa\] *= .*/set Cohesion [MPa] = 500/')" \
  --output "$work/far" > "$work/log3" 2>&1
code=$?
[ $code = 1 ] && grep -q "step 3" "$work/log3" && grep -q "reach" "$work/log3" && ! grep -q "done in" "$work/log3"
result unreachable $? "exit $code: $(grep -m1 'step 3' "$work/log3")"

# Bad input: exit 2, the entry named, no run started.
check_bad() { # NAME SED-EXPRESSION EXPECTED-TEXT
  "$solver" calibrate "$(variant "$plan" "bad_$1" "$2")" --output "$work/bad" > "$work/bad.log" 2>&1
  local code=$?
  [ $code = 2 ] && grep -qF "$3" "$work/bad.log" && [ ! -d "$work/bad/runs" ]
  result "bad_$1" $? "exit $code: $(head -c 300 "$work/bad.log")"
}
check_bad range 's/set Cohesion range \[MPa\] *= .*/set Cohesion range [MPa] = 48, 24/' "Cohesion range [MPa]"
check_bad interface 's/set Interface *= .*/set Interface = granite/' "subsection Interface granite"
check_bad entry 's/set Centre runs/set Centre run/' "Centre run"
check_bad factors 's/set Factors *= .*/set Factors = cohesion/' "Factors"

# The thesis's two-step procedure, stopped in its design.
two="$plans/small_strong_rock.prm"
"$solver" calibrate "$two" --output "$work/two" > "$work/two.log" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "design 1/" "$work/two.log" && break; sleep 1; done
kill -TERM $pid
wait $pid
code=$?
[ $code = 130 ] && grep -q "status: \*\*interrupted" "$work/two/report.md"
result interrupted $? "exit $code after $(grep -c 'done in' "$work/two.log") runs"
python3 - "$work/two/calibration.json" "$work/two/report.md" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
r2 = c["tc_sweep"]["r_squared"]
print(f"t_c sweep: BTS = {c['tc_sweep']['intercept_MPa']:.3f} + {c['tc_sweep']['slope']:.4f} t_c, R^2 = {r2:.5f}")
k = c["tc_coupling"]
print(f"BTS at the design's bounds of c_c, phi_c: {k['bts_lower_bounds_MPa']:.3f}, {k['bts_upper_bounds_MPa']:.3f}"
      f" against {k['bts_on_line_MPa']:.3f} MPa on the line ({100 * k['relative_change']:.1f} %)")
sys.exit(not (r2 > 0.99 and "Does the BTS depend on c_c" in open(sys.argv[2]).read()))
PY
result tc_sweep $? "step 1's line and its coupling check (above)"
finished=$(grep -c "done in" "$work/two.log")
"$solver" calibrate "$two" --output "$work/two" > "$work/two2.log" 2>&1 &
pid=$!
for _ in $(seq 60); do grep -q "step 2, design: " "$work/two2.log" && break; sleep 1; done
kill -TERM $pid
wait $pid
kept=$(grep -o "[0-9]* done before, kept" "$work/two2.log" | awk '{s += $1} END {print s + 0}')
[ "$kept" -ge "$finished" ]
result resumes_after_interrupt $? "$kept runs kept of $finished finished before the interrupt"

echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
