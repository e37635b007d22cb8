#!/usr/bin/env bash
# A scene on 2 MPI ranks must give the time series of 1 rank (energies, counts,
# reactions, displacements) to 1e-10 relative. Usage: mpi_equal.sh SOLVER SCENE.prm
set -euo pipefail
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
solver="$1" scene="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$solver" run "$scene" --output "$work/one" --quiet
mpirun -np 2 --oversubscribe "$solver" run "$scene" --output "$work/two" --quiet
grep -q '"ranks": 2' "$work/two/summary.json" || { echo "FAIL: the 2-rank run did not run on 2 ranks"; exit 1; }
# Relative 1e-10; an absolute floor of 1e-12 for entries that are round-off around
# zero (e.g. 1e-60 m displacements ahead of a wave front) and for the energy error.
if numdiff -q -s ', \n' -r 1e-10 -a 1e-12 "$work/one/time_series.csv" "$work/two/time_series.csv"; then
  echo "$(wc -l < "$work/one/time_series.csv") samples equal on 1 and 2 ranks"
  echo "1 passed, 0 failed"
else
  numdiff -s ', \n' -r 1e-10 -a 1e-12 "$work/one/time_series.csv" "$work/two/time_series.csv" | head -20
  exit 1
fi
