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

# check_output NAME PATTERN DIR: good.prm (as NAME.prm) with --output DIR, which
# must be refused and left as it was (missing, or the same file or device).
check_output() {
  local name="$1" pattern="$2" dir="$3"
  local prm="$work/$name.prm" before after
  cp "$here/good.prm" "$prm"
  before="$(stat -c '%F %s %Y' "$dir" 2>/dev/null || echo missing)"
  "$solver" run "$prm" --output "$dir" --quiet > "$work/$name.log" 2>&1
  local code=$?
  after="$(stat -c '%F %s %Y' "$dir" 2>/dev/null || echo missing)"
  if [ "$code" -eq 2 ] && grep -qE -- "$pattern" "$work/$name.log" && grep -q "$name.prm" "$work/$name.log" && [ "$before" = "$after" ]; then
    echo "ok   $name: $(cat "$work/$name.log")"
    passed=$((passed + 1))
  else
    echo "FAIL $name (exit $code, want 2; want /$pattern/; '$dir' before: $before, after: $after): $(cat "$work/$name.log")"
    failed=$((failed + 1))
  fi
}

"$solver" run "$here/good.prm" --output "$work/good" --quiet > "$work/good.log" 2>&1 ||
  { echo "FAIL the valid scene does not run: $(cat "$work/good.log")"; exit 1; }

check bad_syntax           "line 3, subsection 'Simulation': 'sett End time = 1e-5' is not a statement"                         's/  set End time \[s\] = 1e-5/  sett End time = 1e-5/'
check unknown_entry        "no entry 'End tim \[s\]'.*did you mean 'End time \[s\]'" 's/  set End time \[s\] = 1e-5/  set End tim [s] = 1e-5/'
check negative_modulus     "Young's modulus"                    "s/  set Young's modulus \[GPa\] = 10/  set Young's modulus [GPa] = -10/"
check poisson_out_of_range "Poisson"                            "s/^subsection Region body/subsection Region body\n  set Poisson's ratio = 0.7/"
check missing_group        "granite.*not a physical surface"    's/Region body/Region granite/; s/Interface body-body/Interface granite-granite/'
check unknown_boundary     "boundary 'rightside'"               's/Boundary right/Boundary rightside/'
check missing_interface    "no 'subsection Interface body-body'" '/^subsection Interface/,/^end/d'
check missing_mesh         "does not exist"                     's#data/square.msh#data/nothing.msh#'
check corrupted_mesh       "square_truncated.msh': Gmsh cannot read it: .*Could not read nodes" 's#data/square.msh#data/square_truncated.msh#'
check inverted_triangle    "inverted"                           's#data/square.msh#data/square_inverted.msh#'
check bad_expression       "not a valid expression"             's/  set x    = 0.1/  set x    = 0.1 * (t +/'
check time_step_too_large  "entry 'Time step \[s\]'.*exceeds the stable bound"         's/  set End time \[s\] = 1e-5/  set End time [s] = 1e-5\n  set Time step [s] = 1e-3/'
check energy_and_opening   "exactly one of"                     's/  set Fracture energy \[J\/m^2\]   = 50/  set Fracture energy [J\/m^2] = 50\n  set Ultimate opening [um] = 3/'
check bad_selection        "Type"                               's/  set Type = fixed/  set Type = glued/'
check pressure_missing     "needs p"                            's/  set Type = fixed/  set Type = pressure/'
check pressure_and_x       "not x or y"                         's/  set Type = velocity/  set Type = pressure\n  set Pressure [Pa] = 1e6/'
check bad_kinematics       "Kinematics"                         's/^subsection Simulation/subsection Simulation\n  set Kinematics = finite/'
check missing_required     "entry 'End time \[s\]' in subsection 'Simulation' must be set" '/End time/d'
check unclosed_subsection  "subsection 'Boundary right' \(line 21\) has no 'end'" '$d'
check unknown_subsection   "no subsection 'Regoin body'.*did you mean 'Region body'" 's/^subsection Simulation/subsection Regoin body\nend\nsubsection Simulation/'
check bad_value            "entry 'Poisson's ratio': '0.7' is not allowed; allowed: a number from -1 to 0.5" "s/^subsection Region body/subsection Region body\n  set Poisson's ratio = 0.7/"
# Repeats: ParameterHandler would keep the last one silently.
check repeated_entry       "line 24: entry 'x' in subsection 'Boundary right' is set a second time \(first at line 23\)" 's/  set x    = 0.1/  set x    = 0.1\n  set x = 0.2/'
check repeated_subsection  "line 21: subsection 'Boundary left' is given a second time \(first at line 18\)" 's/^subsection Boundary right/subsection Boundary left\n  set Type = free\nend\nsubsection Boundary right/'
# Expressions that are not finite where they are first used (t = 0, on the mesh).
check expression_infinite  "entry 'x': '1/t' is infinite at t = 0 s" 's/  set x    = 0.1/  set x    = 1\/t/'
check expression_nan       "entry 'Initial velocity x \[m/s\]': 'sqrt\(x - 0.5\)' is NaN at t = 0 s, x = 0 m" 's/^subsection Simulation/subsection Simulation\n  set Initial velocity x [m\/s] = sqrt(x - 0.5)/'
# Meshes: names that mean two groups, incoherent or 3-D nodes, wrong counts.
check duplicate_group_name "square_duplicate_name.msh': two physical curves are named 'left' \(tags 2 and 3\)" 's#data/square.msh#data/square_duplicate_name.msh#'
check surface_curve_name   "physical surface 'body' \(tag 1\) has the name of physical curve 'body' \(tag 5\)" 's#data/square.msh#data/square_surface_curve_name.msh#'
check duplicate_node       "square_duplicate_node.msh', nodes 9 and 10: two distinct nodes at \(0.5, 0.5\).*hidden crack" 's#data/square.msh#data/square_duplicate_node.msh#'
check node_off_plane       "square_z.msh', node 9: a node at \(0.5, 0.5\) has z = 0.01" 's#data/square.msh#data/square_z.msh#'
check quadrilaterals       "square_quads.msh': element type 3 \\(Quadrilateral 4, in entity \\(2, 1\\)\\) is not supported: cfm takes 3-node triangles" 's#data/square.msh#data/square_quads.msh#'
# The output directory: checked before anything is written.
touch "$work/a_file"
check_output output_in_proc  "--output: the output directory '/proc/x' cannot be created" /proc/x
check_output output_is_file  "--output: the output directory '.*a_file' is a regular file, not a directory" "$work/a_file"
check_output output_dev_null "--output: the output directory '/dev/null' is a character device" /dev/null
# The same from the file's entry (no --output).
sed 's/^subsection Mesh/subsection Output\n  set Directory = \/dev\/null\nend\nsubsection Mesh/' "$here/good.prm" > "$work/output_entry.prm"
"$solver" run "$work/output_entry.prm" --quiet > "$work/output_entry.log" 2>&1
code=$?
if [ "$code" -eq 2 ] && grep -q "output_entry.prm', subsection 'Output', entry 'Directory': the output directory '/dev/null' is a character device" "$work/output_entry.log"; then
  echo "ok   output_entry: $(cat "$work/output_entry.log")"
  passed=$((passed + 1))
else
  echo "FAIL output_entry (exit $code, want 2): $(cat "$work/output_entry.log")"
  failed=$((failed + 1))
fi

# Tool cases: contact on, a platen appended at the end of the file.
on='s/^subsection Simulation/subsection Simulation\n  set Contact = true/;'
tool='$a subsection Tool platen\n  set Motion = velocity\n  set Velocity y [m/s] = -0.1\n'
check tool_without_contact "set 'Contact = true'"   "${tool}  set Vertices = 0, 1; 1, 1; 1, 1.1; 0, 1.1\nend"
check tool_clockwise       "counter-clockwise"      "${on}${tool}  set Vertices = 0, 1; 0, 1.1; 1, 1.1; 1, 1\nend"
check tool_bad_vertex      "is not 'x, y'"          "${on}${tool}  set Vertices = 0, 1; 1 1; 1, 1.1\nend"
check tool_region_friction "not 'region: angle'"  "${on}${tool}  set Vertices = 0, 1; 1, 1; 1, 1.1; 0, 1.1\n  set Friction angles by region [deg] = body 5\nend"
check tool_curve_and_vertices "not both"            "${on}${tool}  set Vertices = 0, 1; 1, 1; 1, 1.1; 0, 1.1\n  set Curve = top\nend"
check tool_curve_on_mesh   "touches the mesh"       "${on}${tool}  set Curve = top\nend"
check tool_velocity_on_fixed "only Motion = velocity" "${on}\$a subsection Tool platen\n  set Motion = fixed\n  set Velocity y [m/s] = -0.1\n  set Vertices = 0, 1; 1, 1; 1, 1.1; 0, 1.1\nend"
# The mixed-mode potential has its own open shear and closure, and needs c_c > 0.
check potential_with_open_shear "Mixed mode = potential.*Open shear stiffness" 's/  set Fracture energy \[J\/m^2\]   = 50/  set Fracture energy [J\/m^2] = 50\n  set Mixed mode = potential\n  set Open shear stiffness = k_s/'
check potential_without_cohesion "Cohesion.*Mixed mode = potential" 's/  set Cohesion \[MPa\]            = 5/  set Cohesion [MPa] = 0\n  set Mixed mode = potential/'
check absorbing_with_component "Boundary right', entry 'x'.*absorbing boundary takes no components" 's/  set Type = velocity/  set Type = absorbing/'
check fields_both_interfaces "Fields.*name one of them" '$a subsection Output\n  set Fields = bulk, interfaces, damaged interfaces\nend'
check probe_nowhere "Probe gauge.*'Points' or by 'Curve'" '$a subsection Probe gauge\n  set Interval [s] = 1e-7\nend'
check probe_bad_point "Probe gauge', entry 'Points'.*is not 'x, y'" '$a subsection Probe gauge\n  set Points = 0.5 0.5\nend'
check probe_outside "Probe gauge', entry 'Points'.*outside the mesh" '$a subsection Probe gauge\n  set Points = 5, 5\nend'
check probe_unknown_curve "Probe gauge', entry 'Curve'.*no physical curve 'nowhere'" '$a subsection Probe gauge\n  set Curve = nowhere\nend'
check bilinear_without_cohesion "Cohesion.*Law = bilinear" 's/  set Cohesion \[MPa\]            = 5/  set Cohesion [MPa] = 0\n  set Law = bilinear/'
check bilinear_brittle "Fracture energy.*t_c\^2/\(2 k_t\)" 's/  set Fracture energy \[J\/m^2\]   = 50/  set Fracture energy [J\/m^2] = 1e-6\n  set Law = bilinear/'
check bilinear_entry_on_RI "Shear fracture energy.*belongs to 'Law = bilinear'" 's/  set Cohesion \[MPa\]            = 5/  set Cohesion [MPa] = 5\n  set Shear fracture energy [J\/m^2] = 10/'
check mixed_mode_value "Mixed mode.*allowed: one of thesis, potential" 's/  set Cohesion \[MPa\]            = 5/  set Cohesion [MPa] = 5\n  set Mixed mode = smooth/'
# Quasi-static controls: staged loading needs a stage and damping to relax with;
# masses are only ever scaled up.
qs='$a subsection Quasi-static\n'
check staged_without_stage   "Stage duration.*must be > 0 for 'Loading = staged'" "${qs}  set Loading = staged\nend"
check staged_without_damping "'staged' relaxes each stage with local damping" "${qs}  set Loading = staged\n  set Stage duration [s] = 1e-6\nend"
check mass_scaling_below_one "Mass scaling"                     "${qs}  set Mass scaling = 0.5\nend"
check loading_value          "Loading.*one of continuous, staged" "${qs}  set Loading = servo\nend"

# deal.II's mangled names ("End_20time_20_5bs_5d") never reach a message.
if grep -lE '_(20|5b|5d|27|2f)' "$work"/*.log; then
  echo "FAIL a message shows a mangled name"
  failed=$((failed + 1))
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
