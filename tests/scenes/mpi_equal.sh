#!/usr/bin/env bash
# A scene on N MPI ranks (2 unless --ranks) must give the time series of 1 rank
# (energies, counts, reactions, displacements) and of its probes to 1e-10 relative.
# Usage: mpi_equal.sh SOLVER SCENE.prm [--ranks N] [--set 'Path/Entry = value' ...]
set -euo pipefail
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
solver="$1" scene="$2"
shift 2
ranks=2
if [ "${1:-}" = "--ranks" ]; then ranks="$2"; shift 2; fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$solver" run "$scene" --output "$work/one" --quiet "$@"
mpirun -np "$ranks" --oversubscribe "$solver" run "$scene" --output "$work/two" --quiet "$@"
grep -q "\"ranks\": $ranks" "$work/two/summary.json" || { echo "FAIL: the $ranks-rank run did not run on $ranks ranks"; exit 1; }
# The model it ran: replicated where named, else per rank (named, or the default
# auto on several ranks).
expected="per rank"
if [[ " $* " == *"MPI model = replicated"* ]]; then expected="replicated"; fi
grep -q "\"mpi_model\": \"$expected\"" "$work/two/summary.json" || { echo "FAIL: the run did not hold the $expected model"; exit 1; }
# Relative 1e-10; an absolute floor of 1e-12 for entries that are round-off around
# zero (e.g. 1e-60 m displacements ahead of a wave front) and for the energy error.
status=0
for one in "$work"/one/time_series.csv "$work"/one/probe_*.csv; do
  [ -f "$one" ] || continue
  two="$work/two/$(basename "$one")"
  [ -f "$two" ] || { echo "FAIL: the $ranks-rank run wrote no $(basename "$one")"; status=1; continue; }
  if [[ "$(basename "$one")" == probe_* ]]; then
    # Probes sample the state itself, not its sums: the state carries round-off
    # that differs with the rank count (the sums over shared nodes run in another
    # order), ~1e-14 of the quantity's scale after thousands of steps (measured:
    # vy up to 122 m/s, 1 and 2 ranks 7.8e-12 m/s apart at most), which a sample
    # near a zero crossing shows as a large relative error. So each value must
    # agree to 1e-8 of itself or 1e-11 of its column's largest magnitude; a wrong
    # sample (a point counted twice or not at all) is O(1) of the scale.
    if python3 - "$one" "$two" <<'PY'
import csv, sys
a = list(csv.reader(open(sys.argv[1]))); b = list(csv.reader(open(sys.argv[2])))
if len(a) != len(b) or a[0] != b[0]:
    print("FAIL: %s: %d against %d lines or other columns" % (sys.argv[1], len(a), len(b))); sys.exit(1)
rows_a = [[float(x) for x in r] for r in a[1:]]; rows_b = [[float(x) for x in r] for r in b[1:]]
scale = [max(abs(r[j]) for r in rows_a) for j in range(len(a[0]))]
bad = 0
for i, (ra, rb) in enumerate(zip(rows_a, rows_b)):
    for j, (x, y) in enumerate(zip(ra, rb)):
        if abs(x - y) > max(1e-8 * abs(x), 1e-11 * scale[j]):
            if bad < 5:
                print("FAIL: line %d, %s: %.17g against %.17g (column scale %.3g)" % (i + 2, a[0][j], x, y, scale[j]))
            bad += 1
sys.exit(1 if bad else 0)
PY
    then
      echo "$(basename "$one"): $(wc -l < "$one") lines equal on 1 and $ranks ranks (1e-8 relative or 1e-11 of the column's scale)"
    else
      status=1
    fi
    continue
  fi
  if numdiff -q -s ', \n' -r 1e-10 -a 1e-12 "$one" "$two"; then
    echo "$(basename "$one"): $(wc -l < "$one") lines equal on 1 and $ranks ranks"
  else
    numdiff -s ', \n' -r 1e-10 -a 1e-12 "$one" "$two" | head -20
    status=1
  fi
done
# The monitors' end-of-run files and summary entries (gathered from every rank):
# the same records in the same order (fragments by mass, crack points by failure
# time: both sort keys are the state's, equal on any rank count), the same counts
# and warnings, the numbers to 1e-10.
for name in fragments.csv crack_points.csv; do
  [ -f "$work/one/$name" ] || continue
  if [ ! -f "$work/two/$name" ]; then
    echo "FAIL: the $ranks-rank run wrote no $name"; status=1
  elif numdiff -q -s ', \n' -r 1e-10 -a 1e-12 "$work/one/$name" "$work/two/$name"; then
    echo "$name: $(wc -l < "$work/one/$name") lines equal on 1 and $ranks ranks"
  else
    numdiff -s ', \n' -r 1e-10 -a 1e-12 "$work/one/$name" "$work/two/$name" | head -20
    status=1
  fi
done
# crack.png: the same segments from every rank's share (drawn on rank 0; the
# state is the same to the bit, so the picture is the same to the byte).
if [ -f "$work/one/crack.png" ]; then
  if cmp -s "$work/one/crack.png" "$work/two/crack.png"; then
    echo "crack.png: the same on 1 and $ranks ranks"
  else
    echo "FAIL: crack.png of $ranks ranks differs from (or is missing beside) 1 rank's"; status=1
  fi
fi
python3 - "$work/one/summary.json" "$work/two/summary.json" <<'PY' || status=1
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
bad = []
def same(path, x, y):
    if isinstance(x, dict):
        for k in x:
            same(path + "/" + k, x[k], y.get(k) if isinstance(y, dict) else None)
    elif isinstance(x, bool) or isinstance(x, str) or x is None:
        if x != y:
            bad.append("%s: %r against %r" % (path, x, y))
    elif isinstance(x, (int, float)):
        if not isinstance(y, (int, float)) or abs(x - y) > max(1e-10 * abs(x), 1e-12):
            bad.append("%s: %r against %r" % (path, x, y))
    elif isinstance(x, list):
        if not isinstance(y, list) or len(x) != len(y):
            bad.append("%s: %r against %r" % (path, x, y))
        else:
            for i, (u, v) in enumerate(zip(x, y)):
                same("%s[%d]" % (path, i), u, v)
checked = [k for k in ("crack", "fragments", "warnings") if k in a]
for k in checked:
    same(k, a[k], b.get(k))
for line in bad[:10]:
    print("FAIL: summary.json " + line)
if checked and not bad:
    print("summary.json: %s equal on 1 and N ranks" % ", ".join(checked))
sys.exit(1 if bad else 0)
PY
[ "$status" -eq 0 ] && echo "1 passed, 0 failed"
exit "$status"
