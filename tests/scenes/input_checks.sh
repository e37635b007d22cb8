#!/usr/bin/env bash
# Inputs that must be accepted, warned about, or stopped during the run (issue 8):
# a byte-order mark, the printed time-step bound typed back, plausibility warnings
# (printed, in summary.json, errors under --strict), an expression that turns NaN
# during the run, a cell turned inside out, mesh-stats counting interface
# points as a run does, and `include` taken from the scene's directory.
# Usage: input_checks.sh SOLVER
set -u
solver="$1"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$here/data" "$work/"
passed=0 failed=0
result() { # result NAME OK DETAIL
  if [ "$2" = 0 ]; then echo "ok   $1: $3"; passed=$((passed + 1)); else echo "FAIL $1: $3"; failed=$((failed + 1)); fi
}
value() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))$2)" "$1" 2>/dev/null; }

# edit BASE NAME SED: writes $work/NAME.prm.
edit() { sed -e "$3" "$here/$1" > "$work/$2.prm"; }

# Accepted: a UTF-8 byte-order mark, Windows line ends.
printf '\xef\xbb\xbf' > "$work/bom.prm"; cat "$here/good.prm" >> "$work/bom.prm"
"$solver" run "$work/bom.prm" --output "$work/out-bom" --quiet > "$work/bom.log" 2>&1
result byte_order_mark $? "$(head -c 300 "$work/bom.log")"
sed 's/$/\r/' "$here/good.prm" > "$work/crlf.prm"
"$solver" run "$work/crlf.prm" --output "$work/out-crlf" --quiet > "$work/crlf.log" 2>&1
result crlf_line_ends $? "$(head -c 300 "$work/crlf.log")"

# The bound a refused step prints is accepted when typed back.
edit good.prm step_large 's/  set End time \[s\] = 1e-5/  set End time [s] = 1e-5\n  set Time step [s] = 1e-3/'
bound="$("$solver" run "$work/step_large.prm" --output "$work/out-step" --quiet 2>&1 | sed -n 's/.*use at most \([^ ]*\) s.*/\1/p')"
edit good.prm step_bound "s/  set End time \[s\] = 1e-5/  set End time [s] = 1e-5\n  set Time step [s] = $bound/"
"$solver" run "$work/step_bound.prm" --output "$work/out-bound" --quiet > "$work/bound.log" 2>&1
code=$?
step="$(value "$work/out-bound/summary.json" "['time_step_s']")"
result time_step_at_printed_bound "$([ -n "$bound" ] && [ $code = 0 ] && echo 0 || echo 1)" "printed 'use at most $bound s', typed back: exit $code, time step $step s $(cat "$work/bound.log")"

# warn NAME PATTERN SED: the edit of plausible.prm warns (run goes on, warning in
# summary.json), and under --strict stops with exit 2 and writes nothing.
warn() {
  local name="$1" pattern="$2" edit="$3" code strict_code count
  sed -e "$edit" "$here/plausible.prm" > "$work/$name.prm"
  if [ "${4:-run}" = run ]; then
    "$solver" run "$work/$name.prm" --output "$work/out-$name" --quiet > "$work/$name.log" 2>&1
    code=$?
    count="$(value "$work/out-$name/summary.json" "['warnings'].__len__()")"
    if ! { [ $code = 0 ] && grep -q "cfm: warning: .*$pattern" "$work/$name.log" && [ "${count:-0}" -ge 1 ] &&
           value "$work/out-$name/summary.json" "['warnings']" | grep -q -- "$(echo "$pattern" | cut -c1-20)"; }; then
      result "$name" 1 "run: exit $code, want 0 with /$pattern/ printed and in summary.json (${count:-no} warnings): $(cat "$work/$name.log")"
      return
    fi
  fi
  "$solver" run "$work/$name.prm" --output "$work/strict-$name" --quiet --strict > "$work/$name.strict.log" 2>&1
  strict_code=$?
  result "$name" "$([ $strict_code = 2 ] && grep -q "$pattern" "$work/$name.strict.log" && grep -q "and --strict: nothing written" "$work/$name.strict.log" && [ ! -e "$work/strict-$name" ] && echo 0 || echo 1)" \
    "$(grep warning "$work/$name.strict.log" | head -1) [--strict: exit $strict_code]"
}

"$solver" run "$here/plausible.prm" --output "$work/out-plausible" --quiet > "$work/plausible.log" 2>&1
result plausible_scene_has_no_warning "$([ $? = 0 ] && [ ! -s "$work/plausible.log" ] && [ "$(value "$work/out-plausible/summary.json" "['warnings']")" = "[]" ] && echo 0 || echo 1)" "$(cat "$work/plausible.log")warnings: $(value "$work/out-plausible/summary.json" "['warnings']")"
warn modulus_in_wrong_unit "E = 0.07 GPa is more than 10x below" "s/  set Young's modulus \[GPa\] = 10/  set Young's modulus [GPa] = 0.07/"
warn density_in_g_per_cm3 "2.65 kg/m^3 is more than 10x below" "s/  set Density \[kg\/m^3\] = 2650/  set Density [kg\/m^3] = 2.65/"
warn metres_read_as_mm   "entry 'Normal stiffness \[MPa/mm\]'.*more than 10x softer" "s/  set Length unit = m/  set Length unit = mm/"
warn too_many_steps      "more than 1e8" "s/  set End time \[s\] = 1e-5/  set End time [s] = 1e4/" strict-only
warn too_much_output     "more than 10 GB" "s/  set End time \[s\] = 1e-5/  set End time [s] = 100/; \$a subsection Output\n  set Field output interval [s] = 1e-6\nend" strict-only

# An expression that turns NaN during the run stops it there, naming the entry.
edit good.prm nan_later 's/  set x    = 0.1/  set x    = 0.1 * sqrt(5e-6 - t)/'
"$solver" run "$work/nan_later.prm" --output "$work/out-nan" --quiet > "$work/nan.log" 2>&1
code=$?
status="$(value "$work/out-nan/summary.json" "['status']")"
result expression_nan_during_run "$([ $code = 2 ] && [ "$status" = bad_input ] && grep -q "subsection 'Boundary right', entry 'x': '0.1 \* sqrt(5e-6 - t)' became NaN at t = " "$work/nan.log" && ! grep -q "non-finite" "$work/nan.log" && echo 0 || echo 1)" \
  "exit $code, status $status: $(cat "$work/nan.log")"

# ... also in the very first step, before any sample was taken (this crashed).
edit good.prm nan_first 's/  set x    = 0.1/  set x    = 0.1 * sqrt(1e-13 - t)/'
"$solver" run "$work/nan_first.prm" --output "$work/out-nan-first" --quiet > "$work/nan_first.log" 2>&1
code=$?
status="$(value "$work/out-nan-first/summary.json" "['status']")"
result expression_nan_in_first_step "$([ $code = 2 ] && [ "$status" = bad_input ] && grep -q "became NaN at t = " "$work/nan_first.log" && echo 0 || echo 1)" \
  "exit $code, status $status: $(cat "$work/nan_first.log")"

# A cell turned inside out stops the run there and names the cell: the top of the
# square thrown down at 2e4 m/s (10x its wave speed) crushes the cells below it
# within a few steps, which no force in the model resists in time.
edit good.prm inverted 's/  set End time \[s\] = 1e-5/  set End time [s] = 1e-4\n  set Initial velocity y [m\/s] = -2e4 * (y > 0.9)/'
"$solver" run "$work/inverted.prm" --output "$work/out-inverted" --quiet > "$work/inverted.log" 2>&1
code=$?
status="$(value "$work/out-inverted/summary.json" "['status']")"
message="$(value "$work/out-inverted/summary.json" "['message']")"
result inverted_cell_stops_the_run "$([ $code = 3 ] && [ "$status" = unstable ] && echo "$message" | grep -q "^triangle [0-9]* of the mesh (region 'body', reference centroid (.*) m) is inverted at t = " && echo 0 || echo 1)" \
  "exit $code, status $status: $message"

# mesh-stats counts the interface points a run makes.
stats="$("$solver" mesh-stats "$work/data/square.msh")"
counted="$(echo "$stats" | sed -n 's/.* \([0-9]*\) interface points (2 per interior edge.*/\1/p' | head -1)"
total="$(value "$work/out-plausible/summary.json" "['interfaces']['total']")"
result mesh_stats_interface_points "$([ -n "$counted" ] && [ "$counted" = "$total" ] && [ "$counted" != 0 ] && echo 0 || echo 1)" "mesh-stats $counted, run $total: $(echo "$stats" | head -1)"

# include: a relative path is taken from the including scene's directory (not the
# working directory), the included file's Region and Interface subsections are
# declared and used, and a missing file names the scene, line and path looked for.
mkdir -p "$work/inc" && cp -r "$work/data" "$work/inc/"
python3 - "$here/good.prm" "$work/inc" <<'PY'
import sys
s = open(sys.argv[1]).read()
a, b = s.index("subsection Region body"), s.index("subsection Boundary left")
open(sys.argv[2] + "/materials.prm", "w").write(s[a:b].replace("= 10", "= 12"))
open(sys.argv[2] + "/scene.prm", "w").write(s[:a] + "include materials.prm  # the rock\n" + s[b:])
open(sys.argv[2] + "/missing.prm", "w").write(s[:a] + "include nothing.prm\n" + s[b:])
PY
(cd / && "$solver" run "$work/inc/scene.prm" --output "$work/out-inc" --quiet > "$work/inc.log" 2>&1)
code=$?
E="$(sed -n "/subsection Region body/,/^end/s/.*set Young's modulus \[GPa\] *= *\([0-9.]*\).*/\1/p" "$work/out-inc/used.prm" 2>/dev/null)"
result include_relative_to_the_scene "$([ $code = 0 ] && [ "$E" = 12 ] && echo 0 || echo 1)" "run from /: exit $code, Region body E = $E GPa (the included file's 12) $(head -c 300 "$work/inc.log")"
"$solver" run "$work/inc/missing.prm" --output "$work/out-inc2" --quiet > "$work/inc2.log" 2>&1
code=$?
result include_missing "$([ $code = 2 ] && grep -q "missing.prm', line 8: include 'nothing.prm': no such file" "$work/inc2.log" && echo 0 || echo 1)" "exit $code: $(head -c 300 "$work/inc2.log")"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
