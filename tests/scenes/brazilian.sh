#!/usr/bin/env bash
# The Brazilian test (prm/brazilian_disc.prm, issue 9): a disc of particles between
# closing platens must split, and the run must say how strong it was.
#  - the peak of sigma_t = 2F/(pi t D) (Eq 6-16) comes before the end and the stress
#    falls below half of it afterwards (the disc failed, it was not just loaded);
#  - the BTS is at most 1.05 t_c: at the centre the vertical interfaces carry
#    sigma_xx = 2F/(pi t D) in tension while sigma_yy is compressive, so they fail
#    once it reaches t_c (5 % for the dynamics of the 30 mm/s platens); and at least
#    0.5 t_c, a guard against failure by crushing under the platens alone (the
#    seed-1 disc splits at 0.81 t_c);
#  - the split is tensile: points failed in tension > 0;
#  - the energy balance holds within 1 % (mixed-mode potential, local damping);
#  - the loading is quasi-static by the guard's measures (doc/quasi-static.md: at
#    the shipped 30 mm/s damping takes 0.4 % of the work and the BTS is that at
#    10 mm/s to 0.05 %): within the kinetic-energy and damping-work limits;
#  - the curve is drawn (brazilian.png).
# Usage: brazilian.sh SOLVER SCENE.prm
set -u
solver="$1" scene="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$solver" run "$scene" --output "$work/out" --quiet > "$work/log" 2>&1 || { echo "FAIL: run: $(cat "$work/log")"; exit 1; }
python3 - "$work/out" <<'PY'
import csv, json, sys, os
out = sys.argv[1]
s = json.load(open(os.path.join(out, "summary.json")))
rows = list(csv.DictReader(open(os.path.join(out, "time_series.csv"))))
stress = [float(r["brazilian_stress_Pa"]) for r in rows]
k = max(range(len(stress)), key=lambda i: stress[i])
t_c = 24.15e6
bts = s["brazilian"]["BTS_Pa"]
after = min(stress[k:])
fm = s["failure_modes"]
print(f"BTS {bts/1e6:.2f} MPa = {bts/t_c:.3f} t_c at t = {rows[k]['time_s']} s (sample {k} of {len(rows)}); "
      f"lowest after the peak {after/1e6:.2f} MPa; failed in tension {fm['failed_in_tension']}, "
      f"in shear {fm['failed_in_shear']}; energy error max {s['energy_balance_error_max']:.2e}")
checks = [(k < len(rows) - 5, "the peak comes before the end"),
          (after < 0.5 * bts, "the stress falls below half the peak"),
          (bts <= 1.05 * t_c, "BTS <= 1.05 t_c"),
          (bts >= 0.5 * t_c, "BTS >= 0.5 t_c"),
          (fm["failed_in_tension"] > 0, "tensile failures"),
          (s["brazilian"]["peak_reached"] is True, "summary says the peak was reached"),
          (s["energy_balance_error_max"] < 0.01, "energy error < 1 %"),
          (abs(bts - 2 * s["brazilian"]["peak_force_N"] / (3.141592653589793 * 0.01 * 0.08)) <= 1e-9 * bts, "Eq 6-16"),
          (s["quasi_static"]["within_limits"] is True, "quasi-static by the guard: KE/W max %.1e, damping/W max %.3f" % (s["quasi_static"]["kinetic_to_external_work_max_while_loading"], s["quasi_static"]["damping_to_external_work_max_while_loading"])),
          (open(os.path.join(out, "brazilian.png"), "rb").read(8) == b"\x89PNG\r\n\x1a\n", "brazilian.png is a PNG")]
bad = [n for ok, n in checks if not ok]
for n in bad:
    print("FAIL:", n)
print("1 passed, 0 failed" if not bad else "0 passed, 1 failed")
sys.exit(1 if bad else 0)
PY
