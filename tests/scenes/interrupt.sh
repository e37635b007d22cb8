#!/usr/bin/env bash
# Ctrl-C (issue 8): a run interrupted by SIGINT finishes its step, writes summary.json
# with status "interrupted", leaves a complete time series and valid .pvd files,
# and exits 130. On several ranks the signal is what ./cfm run -n turns Ctrl-C
# into: SIGUSR1 to mpirun, which forwards it to the ranks and returns their 130.
# The redirected output holds no terminal control codes, also under mpirun, whose
# ranks see a pseudo-terminal.
# Usage: interrupt.sh SOLVER SCENE.prm RANKS
set -u
solver="$1" scene="$2" ranks="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# The scene, 10x longer (the run must still be going when the signal comes), its
# mesh path made absolute.
dir="$(cd "$(dirname "$scene")" && pwd)"
end_time="$(python3 -c "print(10 * $(sed -n 's#^\s*set End time \[s\]\s*=\s*\(.*\)#\1#p' "$scene"))")"
sed -e "s#^\(\s*set File\s*=\s*\)\([^/].*\)#\1$dir/\2#" \
    -e "s#^\(\s*set End time \[s\]\s*=\s*\).*#\1$end_time#" "$scene" > "$work/scene.prm"
out="$work/run"
if [ "$ranks" = 1 ]; then
  "$solver" run "$work/scene.prm" --output "$out" > "$work/log" 2>&1 &
else
  mpirun -np "$ranks" --oversubscribe "$solver" run "$work/scene.prm" --output "$out" > "$work/log" 2>&1 &
fi
pid=$!
# Interrupt once the time loop is under way (a few rows in the time series).
for _ in $(seq 600); do
  [ "$(cat "$out/time_series.csv" 2>/dev/null | wc -l)" -ge 5 ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.2
done
kill "-$([ "$ranks" = 1 ] && echo INT || echo USR1)" "$pid"
wait "$pid"
code=$?
cat "$work/log"
python3 - "$out" "$code" "$ranks" "$work/log" "$end_time" <<'PY'
import json, os, sys, xml.etree.ElementTree as ET
out, code, ranks, log, end_time = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], float(sys.argv[5])
checks = []
def check(name, ok, detail):
    checks.append((name, bool(ok), detail))
check("exit code", code == 130, "%d (want 130)" % code)
s = json.load(open(os.path.join(out, "summary.json")))
check("status interrupted", s["status"] == "interrupted", s["status"])
check("stopped early", 0 < s["steps"] and s["simulated_time_s"] < 0.5 * end_time,
      "%d steps, t = %.3g of %.3g s" % (s["steps"], s["simulated_time_s"], end_time))
check("ranks", s["ranks"] == ranks, str(s["ranks"]))
rows = open(os.path.join(out, "time_series.csv")).read()
lines = rows.splitlines()
widths = {len(l.split(",")) for l in lines}
check("time series complete", rows.endswith("\n") and len(widths) == 1 and len(lines) >= 3,
      "%d rows, field counts %s" % (len(lines) - 1, sorted(widths)))
check("last row is the last step", int(lines[-1].split(",")[0]) == s["steps"] - 1,
      "row step %s, steps %d" % (lines[-1].split(",")[0], s["steps"]))
for pvd in ("bulk.pvd", "interfaces.pvd"):
    sets = ET.parse(os.path.join(out, pvd)).getroot().iter("DataSet")
    files = [d.get("file") for d in sets]
    missing = [f for f in files if not os.path.exists(os.path.join(out, f))]
    check(pvd + " valid", files and not missing, "%d frames, missing %s" % (len(files), missing))
text = open(log, "rb").read()
check("no terminal control codes", b"\r" not in text and b"\x1b" not in text, "%d bytes of output" % len(text))
check("says interrupted", b"cfm: interrupted" in text, "")
failed = 0
for name, ok, detail in checks:
    print(("ok   " if ok else "FAIL ") + name + ": " + detail)
    failed += not ok
print("%d passed, %d failed" % (len(checks) - failed, failed))
sys.exit(1 if failed else 0)
PY
