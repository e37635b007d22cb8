#!/usr/bin/env bash
# A static start with no equilibrium, on 1 and N ranks: cut_blocks.prm under
# gravity leaves the top piece free in y (held in x only) with its weight pushing
# it, so there is no static solution. Every rank count must stop with the same
# message naming that piece (near its box's centre, (1, 1.5) m) and the mode,
# exit code 2, and no hang (a rank that decided alone would leave the others
# waiting until the timeout).
# Usage: static_no_equilibrium.sh SOLVER RANKS
set -u
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
solver="$1" ranks="$2"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
want="the body of cells near (1, 1.5) m can move freely (y translation: no prescribed displacement stops it) and its loads push it that way"
status=0
for n in 1 "$ranks"; do
  timeout 120 mpirun -np "$n" --oversubscribe "$solver" run "$here/mpi/cut_blocks.prm" --output "$work/out$n" \
    --quiet --set "Simulation/MPI model = per rank" --set "Simulation/Body force y [m/s^2] = -9.81" > "$work/log" 2>&1
  code=$?
  if [ "$code" -eq 2 ] && grep -qF -- "$want" "$work/log"; then
    echo "ok   $n rank(s): $(grep -m1 -F -- "$want" "$work/log")"
  else
    echo "FAIL $n rank(s) (exit $code, want 2 and: $want):"
    cat "$work/log"
    status=1
  fi
done
exit $status
