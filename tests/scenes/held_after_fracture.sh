#!/usr/bin/env bash
# Held after fracture (issue 8): a scene whose loads are held after a crack has
# run must keep its energy. Runs SCENE.prm to END_TIME (10x past the end of its
# crack growth) and checks, from time_series.csv, with t_r = END_TIME x ARREST
# (default 1/10) the time by which the scene's crack has arrested:
#  - the energy-balance error stays below 1 % at every sample, from the first;
#  - the broken count grows by less than 5 % after t_r (an undamped plate rings
#    for ever, and its waves may still tip a few points of a ligament: the default
#    scene on its Delaunay mesh goes from 266 to 269 between 160 and 800 us, the
#    energy error staying below 0.24 % (237 to 244 from 80 us on the
#    Frontal-Delaunay mesh before issue 10);
#  - the mechanical energy (kinetic + bulk + interface + contact elastic) never
#    rises more than 1 % of the external work above its value at t_r (nothing
#    feeds it once the loads are held);
#  - damage stops spreading: damaged + broken points grow by less than 5 % after
#    t_r, or, where the ringing still damages points for a while after t_r, by
#    less than 1 % over the second half of the run (a law that pumped energy spread
#    the damage from 1 046 to 2 534 points in the default scene, faster and faster,
#    issue 8; the granite-like plate with the mixed-mode potential goes 960 ->
#    1 007 -> 1 011 at 0.2, 1 and 2 ms while its kinetic energy falls 4x, the
#    waves' energy paying for it at an energy error of 0.2 %).
# Usage: held_after_fracture.sh SOLVER SCENE.prm END_TIME [RANKS] [contact] [ARREST]
set -euo pipefail
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
solver="$1" scene="$2" end_time="$3" ranks="${4:-1}" contact="${5:-}" arrest="${6:-0.1}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# The scene with its end time (and contact) changed; the mesh path made absolute.
dir="$(cd "$(dirname "$scene")" && pwd)"
sed -e "s|^\( *set End time \[s\] *=\).*|\1 $end_time|" \
    -e "s|^\( *set File *= *\)\([^/].*\)|\1$dir/\2|" "$scene" > "$work/scene.prm"
if [ "$contact" = contact ]; then
  sed -i 's/^subsection Simulation/subsection Simulation\n  set Contact = true/' "$work/scene.prm"
fi
if [ "$ranks" = 1 ]; then
  "$solver" run "$work/scene.prm" --output "$work/run" --quiet
else
  mpirun -np "$ranks" --oversubscribe "$solver" run "$work/scene.prm" --output "$work/run" --quiet
fi
series="$work/run/time_series.csv"
awk -F, -v T="$end_time" -v A="$arrest" '
  NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  {
    n++; t[n] = $col["time_s"]; err[n] = $col["energy_error"]; b[n] = $col["broken"]
    d[n] = $col["damaged"] + $col["broken"]; w = $col["external_work_J"]; if (w > wmax) wmax = w
    mech[n] = $col["kinetic_J"] + $col["bulk_elastic_J"] + $col["interface_elastic_J"]
    if ("contact_elastic_J" in col) mech[n] += $col["contact_elastic_J"]
    if (err[n] > emax || err[n] != err[n]) { emax = err[n]; temax = t[n] }
  }
  END {
    arrest = 1; half = 1
    for (i = 1; i <= n; ++i) { if (t[i] <= A * T) arrest = i; if (t[i] <= 0.5 * T) half = i }
    rise = 0
    for (i = arrest; i <= n; ++i) if (mech[i] - mech[arrest] > rise) rise = mech[i] - mech[arrest]
    spread = d[arrest] > 0 ? (d[n] - d[arrest]) / d[arrest] : 0
    late   = d[half] > 0 ? (d[n] - d[half]) / d[half] : 0
    grown  = b[arrest] > 0 ? (b[n] - b[arrest]) / b[arrest] : 0
    printf "energy error max %.3g at %.3g s; at t_r = %.3g s %d broken, at the end (%.3g s) %d\n", emax, temax, t[arrest], b[arrest], t[n], b[n]
    printf "after t_r: mechanical energy rise %.3g of the external work %.3g J; damaged+broken %d -> %d (%+.2f %%), %+.2f %% over the second half\n", rise / wmax, wmax, d[arrest], d[n], 100 * spread, 100 * late
    fail = 0
    if (!(emax < 0.01)) { print "FAIL: energy-balance error reached " emax " (limit 1 %)"; fail = 1 }
    if (!(grown < 0.05)) { print "FAIL: the crack kept growing after t_r"; fail = 1 }
    if (!(rise <= 0.01 * wmax)) { print "FAIL: the mechanical energy rose by " rise / wmax " of the external work after arrest"; fail = 1 }
    if (!(spread < 0.05 || late < 0.01)) { print "FAIL: damage kept spreading after arrest"; fail = 1 }
    if (wmax <= 0) { print "FAIL: no external work"; fail = 1 }
    print fail ? "0 passed, 1 failed" : "1 passed, 0 failed"
    exit fail
  }' "$series"
