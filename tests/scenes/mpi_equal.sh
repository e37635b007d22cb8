#!/usr/bin/env bash
# A scene on 2 MPI ranks must give the time series of 1 rank (energies, counts,
# reactions, displacements) and of its probes to 1e-10 relative.
# Usage: mpi_equal.sh SOLVER SCENE.prm [--set 'Path/Entry = value' ...]
set -euo pipefail
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
solver="$1" scene="$2"
shift 2
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$solver" run "$scene" --output "$work/one" --quiet "$@"
mpirun -np 2 --oversubscribe "$solver" run "$scene" --output "$work/two" --quiet "$@"
grep -q '"ranks": 2' "$work/two/summary.json" || { echo "FAIL: the 2-rank run did not run on 2 ranks"; exit 1; }
# Relative 1e-10; an absolute floor of 1e-12 for entries that are round-off around
# zero (e.g. 1e-60 m displacements ahead of a wave front) and for the energy error.
status=0
for one in "$work"/one/time_series.csv "$work"/one/probe_*.csv; do
  [ -f "$one" ] || continue
  two="$work/two/$(basename "$one")"
  [ -f "$two" ] || { echo "FAIL: the 2-rank run wrote no $(basename "$one")"; status=1; continue; }
  # Probes sample the state itself, not its sums: a stress of 1e3 Pa where the
  # field is 1e7 Pa carries the state's round-off (which differs with the rank
  # count: the sums over shared nodes run in another order) at 1e-15 of the
  # field's scale, i.e. 1e-11 of its own value; 1e-8 relative leaves room for
  # that, and a wrong sample (a point counted twice or not at all) is O(1).
  relative=1e-10
  case "$(basename "$one")" in probe_*) relative=1e-8 ;; esac
  if numdiff -q -s ', \n' -r "$relative" -a 1e-12 "$one" "$two"; then
    echo "$(basename "$one"): $(wc -l < "$one") lines equal on 1 and 2 ranks"
  else
    numdiff -s ', \n' -r "$relative" -a 1e-12 "$one" "$two" | head -20
    status=1
  fi
done
[ "$status" -eq 0 ] && echo "1 passed, 0 failed"
exit "$status"
