#!/usr/bin/env bash
# An elastic Brazilian disc (issue 9, verification; tests/scenes/elastic_brazilian.prm):
# a Gmsh disc of D = 80 mm between frictionless rigid platens, loaded and settled.
# At the centre, Hertz's solution for two opposite line loads P (per thickness t)
# gives sigma_xx = 2P/(pi D t) (tension) and sigma_yy = -6P/(pi D t); checked on the
# area-weighted mean over the cells whose centroid lies within 3 mm of the centre.
# Tolerance 2 %: the mean over r < 3 mm of the exact field is 0.6 % below the
# centre value for sigma_xx (it falls as ((D^2 - 4x^2)/(D^2 + 4x^2))^2 along the
# horizontal diameter), the platens' contact width (~1 mm of 80) changes the centre
# stress by < 0.1 %, and the CST's constant stress per 2 mm cell is exact for
# linear fields; the rest is the residual dynamics of the settled state.
# Usage: elastic_brazilian.sh SOLVER SCENE.prm
set -u
solver="$1" scene="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$solver" run "$scene" --output "$work/out" --quiet > "$work/log" 2>&1 || { echo "FAIL: run: $(cat "$work/log")"; exit 1; }
python3 - "$work/out" <<'PY'
import json, math, os, re, struct, sys
out = sys.argv[1]
fields = os.path.join(out, "fields")
last = sorted(x for x in os.listdir(fields) if x.startswith("bulk"))[-1]
f = open(os.path.join(fields, last), "rb").read()
i = f.index(b'<AppendedData encoding="raw">')
base = f.index(b"_", i) + 1
offs = {}
for m in re.finditer(r'<DataArray type="(\w+)" Name="([^"]+)" NumberOfComponents="(\d+)" '
                     r'format="appended" offset="(\d+)"', f[:i].decode()):
    offs[m.group(2)] = (m.group(1), int(m.group(3)), int(m.group(4)))
def array(name):
    kind, nc, off = offs[name]
    fmt = {"Float32": "f", "Float64": "d", "Int32": "i"}[kind]
    n = struct.unpack("<Q", f[base + off:base + off + 8])[0]
    v = struct.unpack("<%d%s" % (n // struct.calcsize(fmt), fmt), f[base + off + 8:base + off + 8 + n])
    return [v[k:k + nc] for k in range(0, len(v), nc)]
X = array("Points"); conn = [c[0] for c in array("connectivity")]; stress = array("stress_xx_yy_xy")
s = json.load(open(os.path.join(out, "summary.json")))
P = abs(s["tools"]["top_platen"]["final_force_y_N"])
P_bottom = abs(s["tools"]["bottom_platen"]["final_force_y_N"])
D, t = 0.08, 0.01
sum_a = sxx = syy = 0.0
for c in range(len(stress)):
    n = conn[3 * c:3 * c + 3]
    (x0, y0), (x1, y1), (x2, y2) = [(X[k][0], X[k][1]) for k in n]
    if math.hypot((x0 + x1 + x2) / 3, (y0 + y1 + y2) / 3) > 3e-3:
        continue
    a = 0.5 * abs((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0))
    sum_a += a; sxx += a * stress[c][0]; syy += a * stress[c][1]
sxx /= sum_a; syy /= sum_a
ref = 2 * P / (math.pi * D * t)
bad = 0
def check(name, ok, text):
    global bad
    print(("ok   " if ok else "FAIL ") + name + ": " + text)
    bad |= not ok
check("load", P > 100 and abs(P - P_bottom) < 0.01 * P,
      f"P = {P:.1f} N top, {P_bottom:.1f} N bottom (balanced within 1 %)")
check("sigma_xx", abs(sxx / ref - 1) < 0.02,
      f"{sxx / 1e6:.4f} MPa vs 2P/(pi D t) = {ref / 1e6:.4f} MPa ({100 * (sxx / ref - 1):+.2f} %)")
check("sigma_yy", abs(syy / (-3 * ref) - 1) < 0.02,
      f"{syy / 1e6:.4f} MPa vs -6P/(pi D t) = {-3 * ref / 1e6:.4f} MPa ({100 * (syy / (-3 * ref) - 1):+.2f} %)")
check("energy", s["energy_balance_error_max"] < 1e-3, f"max energy error {s['energy_balance_error_max']:.1e}")
check("settled", s["energy"]["kinetic_J"] < 1e-6 * s["energy"]["bulk_elastic_J"],
      f"kinetic {s['energy']['kinetic_J']:.1e} J of {s['energy']['bulk_elastic_J']:.1e} J stored")
sys.exit(bad)
PY
