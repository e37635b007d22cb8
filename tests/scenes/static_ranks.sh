#!/usr/bin/env bash
# The static start on ranks (issue 11, item 6): a per-rank model on N ranks solves
# K u = f with Trilinos on the distributed model (each rank its rows; MUMPS, KLU
# or CG + ML) and must find the state 1 rank finds with CHOLMOD: the stored
# energies to 1e-10 relative (two direct solvers of a system of condition ~1e7
# differ by ~1e-14 in u), then the dynamic run held at that state: every
# time-series column within 1e-9 of its largest magnitude, a vector's components
# of the vector's (the y reactions are 1e-4 of the x ones: their round-off is not
# small relative to themselves), an energy of the largest energy's (a held
# state's kinetic energy is the stored one's round-off), a displacement of the
# largest displacement's,
# the largest energy error the same to 1e-3 of itself (a held state's is
# round-off, ~5e-7, and differs in its last digits); probed displacements within
# 1e-9 of their largest (a free piece pinned at another node moves).
# Usage: static_ranks.sh SOLVER SCENE.prm RANKS [--set ...]
set -euo pipefail
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
solver="$1" scene="$2" ranks="$3"
shift 3
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$solver" run "$scene" --output "$work/one" --quiet "$@"
mpirun -np "$ranks" --oversubscribe "$solver" run "$scene" --output "$work/ranks" --quiet \
  --set "Simulation/MPI model = per rank" "$@"
python3 - "$work/one" "$work/ranks" "$ranks" <<'PY'
import csv, json, os, sys
one, ranks, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
a, b = (json.load(open(os.path.join(d, "summary.json"))) for d in (one, ranks))
failures = 0
def check(name, ok, detail):
    global failures
    print(("ok   " if ok else "FAIL ") + name + ": " + detail)
    failures += 0 if ok else 1
check("per-rank model on %d ranks" % n, b["ranks"] == n and b["mpi_model"] == "per rank", "%d, %s" % (b["ranks"], b["mpi_model"]))
for key in ("stored_energy_J", "bulk_energy_J", "interface_energy_J"):
    x, y = a["initial_state"][key], b["initial_state"][key]
    check(key, abs(x - y) <= 1e-10 * abs(x) and x > 0, "%.15g (1 rank, CHOLMOD) against %.15g, %.1e relative" % (x, y, abs(x - y) / abs(x)))
check("residual", b["initial_state"]["residual"] < 1e-12, "%.2e (1 rank %.2e)" % (b["initial_state"]["residual"], a["initial_state"]["residual"]))
A = list(csv.reader(open(os.path.join(one, "time_series.csv"))))
B = list(csv.reader(open(os.path.join(ranks, "time_series.csv"))))
check("time series", A[0] == B[0] and len(A) == len(B), "%d rows against %d" % (len(B) - 1, len(A) - 1))
worst, where = 0.0, ""
for j, name in enumerate(A[0]):
    if name == "energy_error":
        ea, eb = (max(abs(float(r[j])) for r in T[1:]) for T in (A, B))
        check("energy error", abs(ea - eb) <= 1e-9 + 1e-3 * ea, "largest %.3e on 1 rank, %.3e on %d" % (ea, eb, n))
        continue
    # A vector's components share its scale (force_x_N[b] and force_y_N[b]);
    # energies share the run's (a held state's kinetic energy is the round-off
    # of the stored one, 1e-11 of it), and so do displacements (a solver's
    # round-off is relative to the largest: a boundary held in x and free in y
    # moves 1e-2 of it in y).
    same = [k for k, other in enumerate(A[0])
            if other.replace("_x_", "_?_").replace("_y_", "_?_") == name.replace("_x_", "_?_").replace("_y_", "_?_")
            or (name.endswith("_J") and other.endswith("_J"))
            or (name.startswith("disp_") and other.startswith("disp_"))]
    scale = max(abs(float(r[k])) for r in A[1:] for k in same) or 1.0
    d = max(abs(float(x[j]) - float(y[j])) for x, y in zip(A[1:], B[1:])) / scale
    if d > worst:
        worst, where = d, name
check("every column within 1e-9 of its scale", worst <= 1e-9, "largest %.1e (%s)" % (worst, where))
# Probes: where the pieces are. A free rigid mode pinned at another node leaves
# the energies and reactions as they were and moves its piece: each file's
# displacements within 1e-9 of the file's largest.
for name in sorted(f for f in os.listdir(one) if f.startswith("probe_") and f.endswith(".csv")):
    A = list(csv.reader(open(os.path.join(one, name))))
    B = list(csv.reader(open(os.path.join(ranks, name)))) if os.path.exists(os.path.join(ranks, name)) else []
    if not (B and A[0] == B[0] and len(A) == len(B)):
        check(name, False, "missing or of another shape on %d ranks" % n)
        continue
    columns = [j for j, c in enumerate(A[0]) if c.startswith("u")]
    scale = max(abs(float(r[j])) for r in A[1:] for j in columns) or 1.0
    d = max(abs(float(x[j]) - float(y[j])) for x, y in zip(A[1:], B[1:]) for j in columns) / scale
    check(name + " displacements within 1e-9 of the largest (%.2e m)" % scale, d <= 1e-9, "%.1e" % d)
sys.exit(1 if failures else 0)
PY
