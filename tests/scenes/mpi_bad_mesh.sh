#!/usr/bin/env bash
# A broken mesh on several ranks: rank 0 reads it (mesh::read_gmsh_on_root) and
# every rank must stop with its message, exit code 2, no output directory and no
# hang (a rank left waiting for the mesh would hold mpirun until the timeout).
# Usage: mpi_bad_mesh.sh SOLVER [RANKS]
set -u
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
solver="$1" ranks="${2:-2}"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$here/data" "$work/"
status=0
for model in replicated "per rank"; do
  for case in "square_truncated.msh:Gmsh cannot read it" "square_inverted.msh:inverted" "nothing.msh:does not exist"; do
    file="${case%%:*}" pattern="${case#*:}"
    prm="$work/bad.prm" out="$work/out"
    sed -e "s#data/square.msh#data/$file#" "$here/good.prm" > "$prm"
    timeout 120 mpirun -np "$ranks" --oversubscribe "$solver" run "$prm" --output "$out" --quiet \
      --set "Simulation/MPI model = $model" > "$work/log" 2>&1
    code=$?
    if [ "$code" -eq 2 ] && grep -q -- "$pattern" "$work/log" && grep -q "$file" "$work/log" && [ ! -e "$out" ]; then
      echo "ok   $model, $file: $(grep -m1 -- "$pattern" "$work/log")"
    else
      echo "FAIL $model, $file (exit $code, want 2; want /$pattern/; output: $([ -e "$out" ] && echo yes || echo no)):"
      cat "$work/log"
      status=1
    fi
    rm -rf "$out"
  done
done
exit $status
