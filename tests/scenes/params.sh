#!/usr/bin/env bash
# `cfm params ROCK.prm` (issue 9, item 3): Augig granite's laboratory properties
# (Table 6-1) must give Table 6-7's micro-parameters in both plane states. The
# thesis prints 3 significant digits: tolerance 0.5 % (half a unit in the last
# digit is 0.25-0.5 %). A rock file without K_IIC is refused, naming the entry.
# Usage: params.sh SOLVER ROCK.prm
set -u
solver="$1" rock="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
result() { if [ "$2" = 0 ]; then echo "ok   $1: $3"; passed=$((passed + 1)); else echo "FAIL $1: $3"; failed=$((failed + 1)); fi; }

"$solver" params "$rock" --output "$work/out" > "$work/log" 2>&1
result runs $? "$(head -3 "$work/log")"
python3 - "$work/out/micro_parameters.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
# Table 6-7: k_t 1.95e6 / 2.06e6 MPa/mm (BTS, plane stress / compression, plane
# strain), k_s 1.98e5 / 2.10e5 MPa/mm, G_f 436 / 413 J/m^2.
want = {"plane_stress": (1.95e15, 1.98e14, 436), "plane_strain": (2.06e15, 2.10e14, 413)}
bad = 0
for plane, (kt, ks, gf) in want.items():
    got = m[plane]
    for name, ref, val in (("k_t", kt, got["normal_stiffness_Pa_per_m"]),
                           ("k_s", ks, got["shear_stiffness_Pa_per_m"]),
                           ("G_f", gf, got["fracture_energy_J_per_m2"])):
        err = abs(val - ref) / ref
        print(f"{plane} {name}: {val:.4g} vs Table 6-7 {ref:.4g} ({100 * err:.2f} %)")
        bad |= err > 5e-3
    # Eq 5-12 with 5-25: k_t = E / w_I (the JSON carries 6 digits).
    bad |= abs(25.8e9 / got["thickness_I_m"] - got["normal_stiffness_Pa_per_m"]) > 1e-5 * kt
sys.exit(bad)
PY
result table_6_7 $? "k_t, k_s, G_f in both plane states"
[ -s "$work/out/interface_plane_stress.prm" ] && grep -q "Normal stiffness \[MPa/mm\] = 1.95" "$work/out/interface_plane_stress.prm"
result snippet $? "$(sed -n 3p "$work/out/interface_plane_stress.prm")"

# The plaster of chapter 7 (prm/rocks/plaster.prm, Table 7-1 and K_IC, K_IIC of
# 7.1.1) must give Table 7-6: k_t 2.50 / 2.61 GPa/mm, k_s 0.698 / 0.727 GPa/mm
# (plane stress / plane strain); 3 digits printed, 0.5 %.
"$solver" params "$(dirname "$rock")/plaster.prm" --output "$work/plaster" > "$work/plaster.log" 2>&1
python3 - "$work/plaster/micro_parameters.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
want = {"plane_stress": (2.50e12, 0.698e12), "plane_strain": (2.61e12, 0.727e12)}
bad = 0
for plane, (kt, ks) in want.items():
    for name, ref, val in (("k_t", kt, m[plane]["normal_stiffness_Pa_per_m"]),
                           ("k_s", ks, m[plane]["shear_stiffness_Pa_per_m"])):
        err = abs(val - ref) / ref
        print(f"plaster {plane} {name}: {val:.4g} vs Table 7-6 {ref:.4g} ({100 * err:.2f} %)")
        bad |= err > 5e-3
sys.exit(bad)
PY
result table_7_6 $? "plaster k_t, k_s in both plane states"

grep -v "Mode II" "$rock" > "$work/no_kii.prm"
"$solver" params "$work/no_kii.prm" --output "$work/out2" > "$work/log2" 2>&1
code=$?
result missing_entry "$([ $code = 2 ] && grep -q "Mode II toughness" "$work/log2" && grep -q "no_kii.prm" "$work/log2" && echo 0 || echo 1)" "exit $code: $(head -c 300 "$work/log2")"
# A scene may give the rock instead of k_t, k_s, G_f: good.prm's body (E 10 GPa,
# nu 0.25 by default, plane stress) with sigma_t 5 MPa, K_IC 1, K_IIC 2 MPa m^0.5:
# k_t = 0.75 E^2 sigma_t/K_IC^2 = 3.75e5 MPa/mm, k_s = 0.75 G E sigma_t/K_IIC^2 =
# 3.75e4 MPa/mm, G_f = (1 + 4) 1e12/1e10 = 500 J/m^2 (Eq 5-27, 5-30), in used.prm.
scenes="$(cd "$(dirname "$0")" && pwd)"
cp -r "$scenes/data" "$work/"
from_rock='/Normal stiffness/d; /Shear stiffness/d; /Fracture energy/d; s/  set Cohesion \[MPa\]            = 5/  set Cohesion [MPa] = 5\n  set Micro-parameters = from rock\n  set Rock tensile strength [MPa] = 5\n  set Mode I toughness [MPa m^0.5] = 1\n  set Mode II toughness [MPa m^0.5] = 2/'
sed -e "$from_rock" "$scenes/good.prm" > "$work/from_rock.prm"
"$solver" run "$work/from_rock.prm" --output "$work/out-rock" --quiet > "$work/rock.log" 2>&1
code=$?
python3 - "$work/out-rock/used.prm" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
want = {"Normal stiffness [MPa/mm]": 3.75e5, "Shear stiffness [MPa/mm]": 3.75e4,
        "Fracture energy [J/m^2]": 500}
bad = 0
for entry, ref in want.items():
    m = re.search(r"set " + re.escape(entry) + r"\s*=\s*([-+0-9.eE]+)", text)
    val = float(m.group(1)) if m else float("nan")
    print(f"used.prm {entry} = {val:g} (want {ref:g})")
    bad |= not abs(val - ref) <= 1e-6 * ref
sys.exit(bad)
PY
used=$?
result scene_from_rock "$([ $code = 0 ] && [ $used = 0 ] && echo 0 || echo 1)" "exit $code $(head -c 300 "$work/rock.log")"
sed -e "$from_rock" -e 's/  set Tensile strength \[MPa\]    = 5/  set Tensile strength [MPa] = 5\n  set Normal stiffness [MPa\/mm] = 1e5/' "$scenes/good.prm" > "$work/both.prm"
"$solver" run "$work/both.prm" --output "$work/out-both" --quiet > "$work/both.log" 2>&1
code=$?
result scene_from_rock_and_given "$([ $code = 2 ] && grep -q "entry 'Normal stiffness \[MPa/mm\]': computed with 'Micro-parameters = from rock'" "$work/both.log" && echo 0 || echo 1)" "exit $code: $(head -c 300 "$work/both.log")"
echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
