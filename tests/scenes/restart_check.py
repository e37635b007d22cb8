#!/usr/bin/env python3
"""Restart from a checkpoint (issue 11, item 5): a run continued from a checkpoint
equals the uninterrupted run, bit for bit, on the same rank count; on another
(--restart-ranks M, the per-rank MPI model) within round-off.

  restart_check.py SOLVER COMPARE SCENE.prm RANKS STOP [--interrupt|--kill]
                   [--restart-ranks M] [--set 'P = v' ...]

1. The whole run, to the scene's End time, writing checkpoints every
   'Output/Checkpoint interval [s]' (they must not change what it computes).
2. The run stopped at STOP [s]: by default a run to End time = STOP (its last
   checkpoint is the step before its end); --interrupt: the whole run signalled
   (SIGINT; SIGUSR1 to mpirun) once its time series passes STOP, the checkpoint
   of an interrupted job (the step where the signal was seen); --kill: killed
   (SIGKILL) once its series passes STOP, a crash: the checkpoint is the last of
   the interval, and the rows and frames written after it must go.
3. Restarts that must be refused, leaving the directory as it was: another scene
   (a changed 'Safety factor'), and on N > 1 ranks another rank count.
4. `--restart DIR` to the End time, then compared with 1.: time_series.csv, the
   probes' CSVs and the monitors' CSVs byte for byte; summary.json key for key
   (leaving out wall-clock times and the restart's own records); the field
   frames value for value (COMPARE --exact).
"""
import glob, json, os, shutil, signal, subprocess, sys, tempfile, time

solver, compare, scene, ranks, stop = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), float(sys.argv[5])
rest = sys.argv[6:]
mode = "stop"
restart_ranks = None
if "--restart-ranks" in rest:
    i = rest.index("--restart-ranks")
    restart_ranks = int(rest[i + 1])
    del rest[i:i + 2]
per_rank = not any("MPI model = replicated" in r for r in rest)  # (auto: per rank on several ranks)
for m in ("--interrupt", "--kill"):
    if m in rest:
        rest.remove(m)
        mode = m[2:]
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
work = tempfile.mkdtemp()
failures = []


def check(name, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + name + (": " + detail if detail else ""))
    if not ok:
        failures.append(name)


def command(out_args, extra=(), on_ranks=None):
    n = ranks if on_ranks is None else on_ranks
    launch = ["mpirun", "-np", str(n), "--oversubscribe"] if n > 1 else []
    return launch + [solver, "run", scene, "--quiet"] + list(out_args) + rest + list(extra)


def run(out_args, extra=(), on_ranks=None, expect=0):
    p = subprocess.run(command(out_args, extra, on_ranks), env=env, capture_output=True, text=True)
    if p.returncode != expect:
        print(p.stdout + p.stderr)
    return p


def summary(directory):
    return json.load(open(os.path.join(directory, "summary.json")))


def continued_step(directory):
    try:
        return summary(directory)["restarted_from"]["step"]
    except (OSError, KeyError, ValueError):
        return "?"


ranks_entries = ("ranks", "partition", "halo", "mpi", "mpi_model")
# Contact's counters of its searches, on another rank count: the restart searches
# afresh at its first step (the surfaces are rebuilt there: doc/design.md,
# Checkpoints), on several ranks a release on any rank makes every rank search,
# and what ranks import is their partition's. (The pairs found, the forces and the
# friction work are compared with the rest.)
contact_search_entries = ("searches", "imported_edges_total")


def without_clock(x):
    """summary.json without what the wall clock or the restart itself writes (and,
    restarted on another rank count, what the rank count is)."""
    if isinstance(x, dict):
        return {k: without_clock(v) for k, v in x.items()
                if k not in ("wall_time_s", "seconds", "check_wall_time_s", "cell_steps_per_s",
                             "restarted_from", "checkpoint", "scene")
                and not (restart_ranks is not None and (k in ranks_entries or k in contact_search_entries))}
    if isinstance(x, list):
        return [without_clock(v) for v in x]
    return x


try:
    full, part = os.path.join(work, "full"), os.path.join(work, "part")
    started = time.time()
    p = run(["--output", full])
    check("the whole run", p.returncode == 0, "exit %d in %.1f s" % (p.returncode, time.time() - started))
    whole = summary(full)
    check("the whole run wrote checkpoints", whole.get("checkpoint", {}).get("written", 0) >= 2,
          json.dumps(whole.get("checkpoint")))

    if mode in ("interrupt", "kill"):
        proc = subprocess.Popen(command(["--output", part]), env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, start_new_session=True)
        series = os.path.join(part, "time_series.csv")
        deadline = time.time() + 600
        while time.time() < deadline and proc.poll() is None:
            try:
                last = open(series).read().splitlines()[-1].split(",")
                if len(last) > 1 and last[1] != "time_s" and float(last[1]) >= stop:
                    break
            except (OSError, IndexError, ValueError):
                pass
            time.sleep(0.02)
        if mode == "kill":
            # The ranks at once, then the launcher (Open MPI puts the ranks in
            # process groups of their own: killing mpirun alone leaves them running).
            def descendants(pid):
                found = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True,
                                       text=True).stdout.split()
                return [int(c) for c in found] + [g for c in found for g in descendants(int(c))]
            for child in descendants(proc.pid):
                try:
                    os.kill(child, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            s = {"steps": -1}
            check("killed", proc.returncode == -signal.SIGKILL and not os.path.exists(os.path.join(part, "summary.json"))
                  and os.path.exists(os.path.join(part, "checkpoint.h5")),
                  "exit %d; %d rows, %d frames written, checkpoint.h5 %s" % (
                      proc.returncode, len(open(series).read().splitlines()) - 1,
                      len(glob.glob(os.path.join(part, "fields", "bulk_*"))),
                      "there" if os.path.exists(os.path.join(part, "checkpoint.h5")) else "missing"))
        else:
            proc.send_signal(signal.SIGINT if ranks == 1 else signal.SIGUSR1)
            proc.communicate()
            s = summary(part)
            check("interrupted", proc.returncode == 130 and s["status"] == "interrupted",
                  "exit %d, status %s at t = %.4g s" % (proc.returncode, s["status"], s["simulated_time_s"]))
            check("a checkpoint the step before the one that measures the stop",
                  s["checkpoint"]["last_step"] == s["steps"] - 1,
                  "checkpoint at step %d, stopped at %d" % (s["checkpoint"]["last_step"], s["steps"]))
    else:
        p = run(["--output", part], ["--set", "Simulation/End time [s] = %.17g" % stop])
        s = summary(part)
        check("the run to %.3g s" % stop, p.returncode == 0 and s["checkpoint"]["last_step"] == s["steps"] - 1,
              "exit %d, %d steps, checkpoint at step %d" % (p.returncode, s["steps"], s["checkpoint"]["last_step"]))
    stopped_at = s["checkpoint"]["last_step"] if "checkpoint" in s else None

    # Refused restarts leave everything as it was.
    before = {f: os.path.getsize(os.path.join(part, f)) for f in os.listdir(part)
              if os.path.isfile(os.path.join(part, f))}
    p = run(["--restart", part], ["--set", "Simulation/Safety factor = 0.123"], expect=2)
    check("another scene is refused", p.returncode == 2 and "is not the scene that wrote the checkpoint" in p.stderr
          and "Safety factor" in p.stderr, p.stderr.strip().splitlines()[-1][:300] if p.stderr.strip() else "")
    if ranks > 1 and not per_rank:
        p = run(["--restart", part], on_ranks=1, expect=2)
        check("another rank count is refused", p.returncode == 2 and "written on %d ranks" % ranks in p.stderr,
              p.stderr.strip().splitlines()[-1][:300] if p.stderr.strip() else "")
    after = {f: os.path.getsize(os.path.join(part, f)) for f in os.listdir(part)
             if os.path.isfile(os.path.join(part, f))}
    check("refused restarts wrote nothing", before == after,
          ", ".join("%s %s -> %s" % (f, before.get(f), after.get(f))
                    for f in sorted(set(before) | set(after)) if before.get(f) != after.get(f)))

    end_time = [l for l in open(os.path.join(full, "used.prm")) if "set End time [s]" in l][0]
    end_time = end_time.split("=")[1].split("#")[0].strip()
    started = time.time()
    p = run(["--restart", part], ["--set", "Simulation/End time [s] = " + end_time], on_ranks=restart_ranks)
    check("the restart" + (" on %d ranks" % restart_ranks if restart_ranks else ""), p.returncode == 0,
          "exit %d in %.1f s, from step %s" % (p.returncode, time.time() - started, continued_step(part)))
    continued = summary(part)
    check("restarted_from", stopped_at is None or continued.get("restarted_from", {}).get("step") == stopped_at,
          json.dumps(continued.get("restarted_from")))

    def numbers_equal(x, y, path, bad):
        """1e-10 relative, 1e-12 absolute (round-off around zero)."""
        if isinstance(x, dict) and isinstance(y, dict):
            for k in sorted(set(x) | set(y)):
                numbers_equal(x.get(k), y.get(k), path + "/" + k, bad)
        elif isinstance(x, list) and isinstance(y, list) and len(x) == len(y):
            for i, (u, v) in enumerate(zip(x, y)):
                numbers_equal(u, v, "%s[%d]" % (path, i), bad)
        elif (isinstance(x, (int, float)) and isinstance(y, (int, float)) and not isinstance(x, bool)
              and not isinstance(y, bool)):
            if abs(x - y) > max(1e-10 * abs(x), 1e-12):
                bad.append("%s: %r against %r" % (path, x, y))
        elif x != y:
            bad.append("%s: %r against %r" % (path, x, y))

    def csv_equal(a, b, probe=False):
        """probe: a probe samples the state, not its sums, and the state's round-off
        differs with the rank count where nodes are shared (mpi_equal.sh): 1e-8 of
        the value or 1e-11 of its column's largest magnitude."""
        if restart_ranks is None:
            return a == b, ""
        bad = []
        if len(a) != len(b):
            return False, "%d rows against %d" % (len(b), len(a))
        scale = {}
        if probe:
            for row in a[1:]:
                for j, u in enumerate(row.split(",")):
                    try:
                        scale[j] = max(scale.get(j, 0.0), abs(float(u)))
                    except ValueError:
                        pass
        for i, (ra, rb) in enumerate(zip(a, b)):
            fa, fb = ra.split(","), rb.split(",")
            if len(fa) != len(fb):
                bad.append("line %d" % (i + 1))
                continue
            for j, (u, v) in enumerate(zip(fa, fb)):
                try:
                    x, y = float(u), float(v)
                except ValueError:
                    if u != v:
                        bad.append("line %d: %r against %r" % (i + 1, u, v))
                    continue
                if probe:
                    if abs(x - y) > max(1e-8 * abs(x), 1e-11 * scale.get(j, 0.0)):
                        bad.append("line %d: %r against %r" % (i + 1, x, y))
                else:
                    numbers_equal(x, y, "line %d" % (i + 1), bad)
        return not bad, "; ".join(bad[:3])

    how = "byte for byte" if restart_ranks is None else "to 1e-10 on %d ranks against %d" % (restart_ranks, ranks)
    # time_series.csv
    a = open(os.path.join(full, "time_series.csv")).read().splitlines()
    b = open(os.path.join(part, "time_series.csv")).read().splitlines()
    ok, detail = csv_equal(a, b)
    check("time_series.csv " + how, ok, detail or "%d rows against %d" % (len(b) - 1, len(a) - 1))
    # Other CSVs: probes (sampled at exact times, so an interrupt changes nothing) and monitors'.
    for f in sorted(os.listdir(full)):
        if f.endswith(".csv") and f != "time_series.csv":
            ok, detail = csv_equal(open(os.path.join(full, f)).read().splitlines(),
                                   open(os.path.join(part, f)).read().splitlines(), f.startswith("probe_"))
            check(f + " " + how, ok, detail)
    for f in sorted(os.listdir(full)):
        if f.endswith(".png"):
            check(f + " byte for byte", os.path.exists(os.path.join(part, f)) and
                  open(os.path.join(full, f), "rb").read() == open(os.path.join(part, f), "rb").read())
    # summary.json
    x, y = without_clock(whole), without_clock(continued)
    if restart_ranks is None:
        differing = [k for k in sorted(set(x) | set(y)) if x.get(k) != y.get(k)]
    else:
        differing = []
        numbers_equal(x, y, "", differing)
    check("summary.json key for key", not differing,
          "differing: " + ", ".join(differing[:5]) if differing else "%d entries; broken %s, energy error %.3g"
          % (len(x), whole.get("interfaces", {}).get("broken"), whole["energy_balance_error"]))
    if "contact" in whole:
        print("     contact: %d searches, %d active pairs at most, friction work %.4g J"
              % (whole["contact"]["searches"], whole["contact"]["active_pairs_max"], whole["contact"]["friction_work_J"]))
    print("     checkpoint: %.0f kB, %.3f s to write (%d written in the whole run)"
          % (whole["checkpoint"]["bytes"] / 1e3, whole["checkpoint"]["seconds"] / max(whole["checkpoint"]["written"], 1),
             whole["checkpoint"]["written"]))
    # Field frames.
    if (os.path.exists(os.path.join(full, "bulk.pvd")) or os.path.exists(os.path.join(full, "bulk.xdmf"))):
        p = subprocess.run([compare, full, part] + (["--exact"] if restart_ranks is None else []),
                           capture_output=True, text=True)
        check("field frames value for value", p.returncode == 0, (p.stdout + p.stderr).strip().replace("\n", "; "))
finally:
    if not os.environ.get("RESTART_CHECK_KEEP"):
        shutil.rmtree(work, ignore_errors=True)
    else:
        print("kept " + work)
print("%d checks failed" % len(failures) if failures else "all checks passed")
sys.exit(1 if failures else 0)
