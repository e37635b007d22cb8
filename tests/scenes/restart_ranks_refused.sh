#!/usr/bin/env bash
# A scene with contact (platens) checkpointed on 2 ranks of the per-rank model and
# restarted on 1: refused with exit code 2 and a message that names both rank
# counts and contact, the directory left as it was (its contact pairs are numbered
# by the ranks that found them: doc/design.md, Checkpoints).
# Usage: restart_ranks_refused.sh SOLVER SCENE.prm
set -euo pipefail
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
solver="$1" scene="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
set_args=(--set "Simulation/MPI model = per rank" --set "Output/Checkpoint interval [s] = 0.2e-3"
          --set "Simulation/End time [s] = 0.3e-3")
mpirun -np 2 --oversubscribe "$solver" run "$scene" --output "$work/two" --quiet "${set_args[@]}" 2>/dev/null
[ -f "$work/two/checkpoint.h5" ] || { echo "FAIL: no checkpoint written"; exit 1; }
before="$(cd "$work/two" && find . -type f -printf '%p %s %T@\n' | sort)"
status=0
"$solver" run "$scene" --restart "$work/two" --quiet "${set_args[@]}" 2>"$work/err" || status=$?
after="$(cd "$work/two" && find . -type f -printf '%p %s %T@\n' | sort)"
message="$(grep 'error' "$work/err" || true)"
echo "exit $status: $message"
[ "$status" -eq 2 ] || { echo "FAIL: exit code $status, not 2"; exit 1; }
[[ "$message" == *"written on 2 ranks and this run has 1"*"contact"* ]] || { echo "FAIL: the message names neither the rank counts nor contact"; exit 1; }
[ "$before" = "$after" ] || { echo "FAIL: the refused restart changed the directory"; exit 1; }
echo "1 passed, 0 failed"
