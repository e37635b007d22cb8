#!/usr/bin/env bash
# Verification (g): broken inputs. Each case breaks the valid scene good.prm once;
# the solver must stop with exit code 2, a message naming the file and the fault,
# and no output directory. Usage: bad_inputs.sh SOLVER
set -u
solver="$1"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$here/data" "$work/"
passed=0 failed=0

# check NAME PATTERN SED-EXPRESSION: apply the edit to good.prm, run, check.
check() {
  local name="$1" pattern="$2" edit="$3"
  local prm="$work/$name.prm" out="$work/out-$name"
  sed -e "$edit" "$here/good.prm" > "$prm"
  "$solver" run "$prm" --output "$out" --quiet > "$work/$name.log" 2>&1
  local code=$?
  local msg
  msg="$(cat "$work/$name.log")"
  if [ "$code" -eq 2 ] && grep -qE -- "$pattern" "$work/$name.log" && grep -q "$name.prm" "$work/$name.log" && [ ! -e "$out" ]; then
    echo "ok   $name: $msg"
    passed=$((passed + 1))
  else
    echo "FAIL $name (exit $code, want 2; want /$pattern/; output dir exists: $([ -e "$out" ] && echo yes || echo no)): $msg"
    failed=$((failed + 1))
  fi
}

"$solver" run "$here/good.prm" --output "$work/good" --quiet > "$work/good.log" 2>&1 ||
  { echo "FAIL the valid scene does not run: $(cat "$work/good.log")"; exit 1; }

check bad_syntax           "Line <3>"                           's/  set End time \[s\] = 1e-5/  sett End time = 1e-5/'
check unknown_entry        "End tim"                            's/  set End time \[s\] = 1e-5/  set End tim [s] = 1e-5/'
check negative_modulus     "Young's modulus"                    "s/  set Young's modulus \[GPa\] = 10/  set Young's modulus [GPa] = -10/"
check poisson_out_of_range "Poisson"                            "s/^subsection Region body/subsection Region body\n  set Poisson's ratio = 0.7/"
check missing_group        "granite.*not a physical surface"    's/Region body/Region granite/; s/Interface body-body/Interface granite-granite/'
check unknown_boundary     "boundary 'rightside'"               's/Boundary right/Boundary rightside/'
check missing_interface    "no 'subsection Interface body-body'" '/^subsection Interface/,/^end/d'
check missing_mesh         "does not exist"                     's#data/square.msh#data/nothing.msh#'
check corrupted_mesh       "square_truncated.msh.*(unexpected end|incomplete|malformed)" 's#data/square.msh#data/square_truncated.msh#'
check inverted_triangle    "inverted"                           's#data/square.msh#data/square_inverted.msh#'
check bad_expression       "not a valid expression"             's/  set x    = 0.1/  set x    = 0.1 * (t +/'
check time_step_too_large  "exceeds the stable bound"           's/  set End time \[s\] = 1e-5/  set End time [s] = 1e-5\n  set Time step [s] = 1e-3/'
check energy_and_opening   "exactly one of"                     's/  set Fracture energy \[J\/m^2\]   = 50/  set Fracture energy [J\/m^2] = 50\n  set Ultimate opening [um] = 3/'
check bad_selection        "Type"                               's/  set Type = fixed/  set Type = glued/'
check pressure_missing     "needs p"                            's/  set Type = fixed/  set Type = pressure/'
check pressure_and_x       "not x or y"                         's/  set Type = velocity/  set Type = pressure\n  set Pressure [Pa] = 1e6/'
check bad_kinematics       "Kinematics"                         's/^subsection Simulation/subsection Simulation\n  set Kinematics = finite/'
# Tool cases: contact on, a platen appended at the end of the file.
on='s/^subsection Simulation/subsection Simulation\n  set Contact = true/;'
tool='$a subsection Tool platen\n  set Motion = velocity\n  set Velocity y [m/s] = -0.1\n'
check tool_without_contact "set 'Contact = true'"   "${tool}  set Vertices = 0, 1; 1, 1; 1, 1.1; 0, 1.1\nend"
check tool_clockwise       "counter-clockwise"      "${on}${tool}  set Vertices = 0, 1; 0, 1.1; 1, 1.1; 1, 1\nend"
check tool_bad_vertex      "is not 'x, y'"          "${on}${tool}  set Vertices = 0, 1; 1 1; 1, 1.1\nend"
check tool_region_friction "not 'region: angle'"  "${on}${tool}  set Vertices = 0, 1; 1, 1; 1, 1.1; 0, 1.1\n  set Friction angles by region [deg] = body 5\nend"
check tool_curve_and_vertices "not both"            "${on}${tool}  set Vertices = 0, 1; 1, 1; 1, 1.1; 0, 1.1\n  set Curve = top\nend"
check tool_curve_on_mesh   "touches the mesh"       "${on}${tool}  set Curve = top\nend"
check tool_velocity_on_fixed "only Motion = velocity" "${on}${tool}  set Vertices = 0, 1; 1, 1; 1, 1.1; 0, 1.1\n  set Motion = fixed\nend"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
