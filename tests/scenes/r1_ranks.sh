#!/usr/bin/env bash
# R1 on its own mesh on N ranks (issue 11, item 6): `cfm reproduce R1 --quick` in
# one process (CHOLMOD) against the per-rank model on N ranks (rank 0 makes the
# mesh and sends the parts; the distributed solve with MUMPS). Every crack-tip
# force F_p(m) must agree to 1e-7 relative: both are direct solves of the same
# system, whose relative residuals are 2-3e-9 (k_t d/E ~ 2000, cond(K) ~ 1e7), and
# two direct solvers' forces were measured 3.3e-9 apart (KLU against CHOLMOD).
# The N-rank report must pass its own checks, be written once, and say that it
# ran on N ranks.
# Usage: r1_ranks.sh SOLVER RANKS
set -euo pipefail
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
solver="$1" ranks="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$solver" reproduce R1 --quick --output "$work/one" > "$work/one.log"
mpirun -np "$ranks" --oversubscribe "$solver" reproduce R1 --quick --output "$work/ranks" > "$work/ranks.log"
python3 - "$work" "$ranks" <<'PY'
import json, sys
work, n = sys.argv[1], int(sys.argv[2])
a, b = (json.load(open(work + "/" + d + "/report.json")) for d in ("one", "ranks"))
log = open(work + "/ranks.log").read()
failures = 0
def check(name, ok, detail):
    global failures
    print(("ok   " if ok else "FAIL ") + name + ": " + detail)
    failures += 0 if ok else 1
solve = [s for s in b["notes"] if s.startswith("implicit solve")]
check("on %d ranks" % n, bool(solve) and ("per-rank model on %d ranks" % n) in solve[0], solve[0] if solve else "no solve note")
check("report written once", log.count("written: ") == 1, "%d times" % log.count("written: "))
check("its own checks", b["all_pass"] is True, str(b["all_pass"]))
one = {r["quantity"]: r["cfm"] for r in a["rows"]}
worst, where, compared = 0.0, "", 0
for r in b["rows"]:
    if not r["quantity"].startswith("F_p(m=") or r["quantity"] not in one:
        continue
    x, y = one[r["quantity"]], r["cfm"]
    compared += 1
    d = abs(x - y) / abs(x)
    if d > worst:
        worst, where = d, r["quantity"]
check("F_p rows compared (10 against Eq 6-4, 9 against the exact field)", compared >= 19, "%d" % compared)
check("F_p within 1e-7 of one process's", worst <= 1e-7, "largest %.1e (%s)" % (worst, where))
sys.exit(1 if failures else 0)
PY
