#!/usr/bin/env bash
# An elastic uniaxial compression test (issue 9, verification;
# tests/scenes/elastic_uniaxial.prm). Between frictionless platens the stress is
# uniaxial and uniform, so the `compression` monitor's tangent-method E and nu (from
# the platens' approach and the sides' mean displacement, converted from plane
# strain) must equal the input E = 25.8 GPa, nu = 0.23 within 1 % (what is left:
# the platens' contact springs, 0.06 % of the compliance, and the ramp's dynamics in
# the loading samples). With 5 deg platen friction the ends cannot expand freely:
# the apparent E rises and nu falls; the size of that end effect is printed and
# must have that sign.
# Usage: elastic_uniaxial.sh SOLVER SCENE.prm
set -u
solver="$1" scene="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$(dirname "$scene")/data" "$work/"
cp "$scene" "$work/frictionless.prm"
sed 's/  set Friction angle \[deg\] = 0/  set Friction angle [deg] = 5/' "$scene" > "$work/friction.prm"
for case in frictionless friction; do
  "$solver" run "$work/$case.prm" --output "$work/$case" --quiet > "$work/$case.log" 2>&1 ||
    { echo "FAIL: run $case: $(cat "$work/$case.log")"; exit 1; }
done
python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
a = json.load(open(os.path.join(work, "frictionless", "summary.json")))["compression"]
b = json.load(open(os.path.join(work, "friction", "summary.json")))["compression"]
E, nu = 25.8e9, 0.23
bad = 0
def check(name, ok, text):
    global bad
    print(("ok   " if ok else "FAIL ") + name + ": " + text)
    bad |= not ok
check("E", abs(a["youngs_modulus_Pa"] / E - 1) < 0.01,
      f"{a['youngs_modulus_Pa'] / 1e9:.3f} GPa vs {E / 1e9} GPa ({100 * (a['youngs_modulus_Pa'] / E - 1):+.2f} %)")
check("nu", abs(a["poissons_ratio"] / nu - 1) < 0.01,
      f"{a['poissons_ratio']:.4f} vs {nu} ({100 * (a['poissons_ratio'] / nu - 1):+.2f} %)")
check("samples", a["samples_in_fit"] >= 10, f"{a['samples_in_fit']} samples in the fit")
dE = b["youngs_modulus_Pa"] / a["youngs_modulus_Pa"] - 1
dnu = b["poissons_ratio"] / a["poissons_ratio"] - 1
check("end_effect", dE >= 0 and dnu <= 0,
      f"5 deg platen friction: E {b['youngs_modulus_Pa'] / 1e9:.3f} GPa ({100 * dE:+.2f} %), "
      f"nu {b['poissons_ratio']:.4f} ({100 * dnu:+.2f} %) against frictionless platens")
sys.exit(bad)
PY
