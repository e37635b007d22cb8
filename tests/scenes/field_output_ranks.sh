#!/usr/bin/env bash
# Field frames written on several ranks hold what one rank writes (issue 11, item
# 4): a scene on 1 rank (VTU) against the same on N ranks with a per-rank model in
# VTU pieces (.pvtu) and in parallel HDF5 (.xdmf), and on 1 rank in HDF5; every
# frame of bulk and interfaces compared cell by cell (cfm-field-compare). Where
# ParaView is installed, its readers open the N-rank series (paraview_open.py).
# Usage: field_output_ranks.sh SOLVER COMPARE SCENE.prm RANKS [PVBATCH] [--set ...]
set -euo pipefail
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
solver="$1" compare="$2" scene="$3" ranks="$4" pvbatch="${5:-}"
shift 5
case "$pvbatch" in *NOTFOUND) pvbatch="" ;; esac
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
per_rank=(--set "Simulation/MPI model = per rank")
"$solver" run "$scene" --output "$work/one" --quiet "$@"
"$solver" run "$scene" --output "$work/one_h5" --quiet --set "Output/Field format = hdf5" "$@"
mpirun -np "$ranks" --oversubscribe "$solver" run "$scene" --output "$work/ranks_vtu" --quiet "${per_rank[@]}" "$@"
mpirun -np "$ranks" --oversubscribe "$solver" run "$scene" --output "$work/ranks_h5" --quiet "${per_rank[@]}" \
  --set "Output/Field format = hdf5" "$@"
status=0
pieces=$(ls "$work"/ranks_vtu/fields/bulk_00000.*.vtu | wc -l)
[ "$pieces" = "$ranks" ] || { echo "FAIL: $pieces bulk pieces in the first frame on $ranks ranks"; status=1; }
for run in one_h5 ranks_vtu ranks_h5; do
  echo "== 1 rank (VTU) against $run"
  "$compare" "$work/one" "$work/$run" || status=1
done
if [ -n "$pvbatch" ]; then
  for run in ranks_vtu ranks_h5; do
    echo "== ParaView opens $run"
    "$pvbatch" "$(dirname "$0")/paraview_open.py" "$work/$run" 2>&1 | grep -v '^\[\|^$' || status=1
  done
fi
exit $status
