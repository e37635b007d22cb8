#!/usr/bin/env bash
# R6 with the rate-independent law (prm/pmma_strip.prm, Law = RI, issue 10): a
# Mode-I crack driven along the centre line of the pre-strained PMMA strip by
# W = 2 E Delta^2/h = 7571 N/m, 26 times G_f, must run near the Rayleigh speed and
# never above it (LEFM's limit for a Mode-I crack; the thesis's RI runs gave 916 m/s
# against its c_R = 906). c_R is solved here from the Rayleigh equation for the
# plane-stress speeds of E, nu, rho (not taken from the thesis):
#  - the steady speed (20-80 % of the run) within [0.95, 1.0] c_R;
#  - the crack crosses the ligament (28 mm) and the interface dissipates G_f per
#    unit crack area (288.5 J/m^2 from t_c, k_t, delta_ut by Eq 5-11), within 2 %:
#    what W brings beyond G_f stays in waves (RI has no rate effect);
#  - the static start holds W L t within 10 % (the slit relieves part of it), the
#    energy balance closes within 1e-3 over the run.
# With LAW = bilinear (linear softening, source/laws/bilinear.cc) the same checks
# hold with its G_f = t_c delta_f/2 (the prm's Ultimate opening as delta_f): a
# rate-independent law of another curve, the cross-check other codes run.
# Usage: pmma_strip_ri.sh SOLVER SCENE.prm [LAW]
set -u
solver="$1" scene="$2" law="${3:-RI}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$solver" run "$scene" --output "$work/out" --quiet --set "Interface upper-lower/Law = $law" \
  > "$work/log" 2>&1 || { echo "FAIL: run: $(cat "$work/log")"; exit 1; }
python3 - "$work/out" "$law" <<'PY'
import json, math, os, sys
s = json.load(open(os.path.join(sys.argv[1], "summary.json")))
E, nu, rho, delta, h, L, t = 3.09e9, 0.35, 1180.0, 0.14e-3, 16e-3, 32e-3, 1e-3
cL = math.sqrt(E / (rho * (1 - nu * nu)))   # plane stress
cS = math.sqrt(E / (2 * (1 + nu) * rho))
k = (cS / cL) ** 2
f = lambda x: (2 - x) ** 2 - 4 * math.sqrt(1 - x) * math.sqrt(1 - k * x)   # x = (c/cS)^2
lo, hi = 0.5, 0.999
for _ in range(200):
    mid = 0.5 * (lo + hi)
    lo, hi = (mid, hi) if f(lo) * f(mid) > 0 else (lo, mid)
cR = cS * math.sqrt(0.5 * (lo + hi))
W = 2 * E * delta ** 2 / h
kt, tc, dut = 5.83e14, 75e6, 7.54e-6
dct = math.e * tc / kt
Gf = tc * dct * (math.e - 2) + 0.5 * tc * (dut - dct)   # Eq 5-11
if sys.argv[2] == "bilinear":
    Gf = 0.5 * tc * dut                                    # the triangle
c = s["crack"]
bad = 0
def check(name, ok, text):
    global bad
    print(("ok   " if ok else "FAIL ") + name + ": " + text)
    bad |= not ok
v = c["steady_speed_m_s"]
check("speed", 0.95 * cR <= v <= cR, f"{v:.0f} +- {c['speed_scatter_m_s']:.0f} m/s = {v / cR:.3f} c_R (c_R {cR:.1f} m/s, c_S {cS:.1f}, c_L {cL:.1f})")
check("length", c["final_length_m"] >= 0.0279, f"{c['final_length_m'] * 1e3:.2f} mm of the 28 mm ligament")
g = c["dissipated_per_crack_area_J_m2"]
check("fracture_energy", abs(g / Gf - 1) < 0.02, f"{g:.1f} J/m^2 per crack area vs G_f {Gf:.1f} (W = {W:.0f} N/m)")
stored = s["initial_state"]["stored_energy_J"]
check("static_start", abs(stored / (W * L * t) - 1) < 0.10, f"{stored:.4f} J vs W L t = {W * L * t:.4f} J")
check("energy", s["energy_balance_error_max"] < 1e-3, f"max {s['energy_balance_error_max']:.1e}")
# Only the centre line can break: the crack cannot fork (no vertex where three
# failed edges meet), however many fronts a point failing ahead of the tip makes.
check("no_branch", c["crack_junctions_max"] == 0 and c["branched"] is False,
      f"{c['crack_junctions_max']} junctions, {c['crack_fronts_max']} fronts at most")
sys.exit(bad)
PY
