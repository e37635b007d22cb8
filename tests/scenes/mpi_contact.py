#!/usr/bin/env python3
"""Contact across MPI ranks (issue 11, item 3): a scene with contact on N ranks of
the per-rank model must give the answers of 1 rank.

  mpi_contact.py SOLVER SCENE.prm RANKS 'PERTURBATION' [--set 'P = v' ...]

"The answers of 1 rank" to what tolerance: on N ranks the sums at a node (its
cells' and interfaces' forces, its contact pairs' reactions, the tools' forces
over the ranks) run in another order, a perturbation of the state of round-off
size, and how far round-off grows depends on the scene (a stiff contact spring
holds a platen's force on a gap of nanometres; friction's stick-slip decides on
the sign of a sum). So the scene's own sensitivity is measured: 1 rank again with
PERTURBATION, a change of round-off size (e.g. the contact stiffness times
1 + 1e-13). Each time-series column of the N-rank run must lie within 10 times
the perturbed run's distance from the 1-rank run (largest over the rows), or
within 1e-10 of the column's largest magnitude, whichever is wider. A pair lost
at a partition boundary or a reaction counted twice is a difference of O(1) of
the contact force, orders of magnitude outside that band (the 1-rank runs of the
scenes tested differ by 1e-15 to 1e-7 of the scale).

Contact counters: the most pairs at once, the released interface edges and the
broken counts must be equal; the N-rank run may search more often (a release on
any rank makes every rank search: the pairs found are the same) but not less;
its summary must show that ranks imported their neighbours' edges (the test
would otherwise not exercise the exchange).
"""
import csv, json, os, shutil, subprocess, sys, tempfile

solver, scene, ranks, perturbation = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
rest = sys.argv[5:]
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
work = tempfile.mkdtemp()
failures = []


def run(name, prefix, extra):
    out = os.path.join(work, name)
    cmd = prefix + [solver, "run", scene, "--output", out, "--quiet"] + rest + extra
    r = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        print("FAIL: %s exited with %d:\n%s" % (" ".join(cmd), r.returncode, r.stdout[-3000:]))
        sys.exit(1)
    rows = list(csv.reader(open(os.path.join(out, "time_series.csv"))))
    return rows[0], [[float(x) for x in row] for row in rows[1:]], json.load(open(os.path.join(out, "summary.json")))


try:
    header, one, s_one = run("one", [], [])
    _, perturbed, _ = run("perturbed", [], ["--set", perturbation])
    mpi = ["mpirun", "-np", str(ranks), "--oversubscribe"]
    header_n, many, s_many = run("many", mpi, ["--set", "Simulation/MPI model = per rank"])
finally:
    shutil.rmtree(work, ignore_errors=True)


def check(name, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + name + (": " + detail if detail else ""))
    if not ok:
        failures.append(name)


check("ran on %d ranks, per rank" % ranks, s_many.get("ranks") == ranks and s_many.get("mpi_model") == "per rank")
check("same columns and rows", header == header_n and len(one) == len(many) == len(perturbed),
      "%d, %d and %d rows" % (len(one), len(perturbed), len(many)))
if not failures:
    worst = []
    for j, column in enumerate(header):
        scale = max(abs(r[j]) for r in one)
        band = max(abs(a[j] - b[j]) for a, b in zip(one, perturbed))
        distance = max(abs(a[j] - b[j]) for a, b in zip(one, many))
        allowed = max(10 * band, 1e-10 * scale)
        worst.append((distance / allowed if allowed > 0 else (0 if distance == 0 else float("inf")), column,
                      distance, band, scale))
        if distance > allowed:
            check("column %s" % column, False, "%d ranks %.3g from 1 rank, the perturbed run %.3g (scale %.3g)"
                  % (ranks, distance, band, scale))
    worst.sort(reverse=True)
    print("     closest to its bound: " + ", ".join("%s %.2g of it (%.2g, band %.2g, scale %.2g)" % (c, q, d, b, s)
                                            for q, c, d, b, s in worst[:3]))
    check("time series within the scene's round-off band", not [f for f in failures if f.startswith("column")],
          "%d columns x %d rows" % (len(header), len(one)))
c1, cn = s_one.get("contact", {}), s_many.get("contact", {})
for key in ("active_pairs_max", "released_interface_edges"):
    check("contact %s equal" % key, c1.get(key) == cn.get(key), "%s against %s" % (c1.get(key), cn.get(key)))
check("interfaces broken equal", s_one.get("interfaces") == s_many.get("interfaces"),
      "%s against %s" % (s_one.get("interfaces"), s_many.get("interfaces")))
check("searches not fewer", cn.get("searches", 0) >= c1.get("searches", 0),
      "%s on %d ranks, %s on 1" % (cn.get("searches"), ranks, c1.get("searches")))
check("imported neighbours' edges", cn.get("imported_edges_total", 0) > 0,
      "%s over the searches" % cn.get("imported_edges_total"))
print("%d passed, %d failed" % (0 if failures else 1, 1 if failures else 0))
sys.exit(1 if failures else 0)
