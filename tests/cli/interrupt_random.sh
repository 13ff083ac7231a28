#!/usr/bin/env bash
# SIGINT and SIGTERM at 20 moments drawn from a fixed seed (issue 15):
# half in the settle of the shaken mount rig, half in its run. Each moment
# is placed from what the run shows, not from absolute times (the
# sanitizer build is 3-5x slower): a settle moment a drawn fraction of the
# settle's measured wall time after the output folder appears (made just
# before the settle), a run moment a drawn fraction of the run's after the
# settle's last progress line. Where a moment really fell is read from the
# outcome ("interrupted while settling" / "interrupted at t ="); a moment
# that missed its phase (a loaded machine) is drawn again closer to the
# phase's start, at most twice. An earlier result is put in the folder
# before each signal. Asserted: exit 130 / 143; in the settle nothing of
# the run is left and the earlier result is removed; in the run a complete
# result (channels.csv parses, every row whole and finite, summary.json
# rows = CSV rows, status interrupted, the last row not after the
# interruption); never a temporary file.
#
# usage: interrupt_random.sh SIDCAR_EXE SOURCE_DIR WORKDIR [SEED]
set -u
if [ $# -lt 3 ]; then
  echo "usage: $0 SIDCAR_EXE SOURCE_DIR WORKDIR [SEED]" >&2
  exit 2
fi
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sc_work_dir "$3"
exec python3 - "$1" "$2" "$3" "${4:-12345}" <<'PY'
import csv, json, math, os, random, re, shutil, signal, subprocess, sys, time

exe, src, work, seed = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
rig = os.path.join(src, "vehicles/mount_rig.urdf")
# dt 2e-5: the settle (1.45 s simulated) takes 5x the steps of the default,
# ~0.15 s of wall time here, wide enough to aim into.
base = [exe, "run", rig, "--shake-freq", "12", "--shake-amp", "5e-4",
        "--dt", "2e-5", "--duration", "1.5"]
passed = failed = 0

def ok(m):
    global passed; passed += 1; print("ok   " + m, flush=True)

def bad(m):
    global failed; failed += 1; print("FAIL " + m, flush=True)

# Calibration: the same run, uninterrupted; its result is also the
# "earlier result" put in each folder.
cal = os.path.join(work, "calibration")
p = subprocess.run(base + ["--output", cal], stdout=subprocess.DEVNULL,
                   stderr=subprocess.PIPE)
if p.returncode != 0:
    print("FAIL the uninterrupted run: exit %d: %s" % (p.returncode,
          p.stderr.decode(errors="replace")))
    sys.exit(1)
measured = json.load(open(cal + "/summary.json"))["measured"]
settle_wall, run_wall = measured["settle_wall_s"], measured["wall_time_s"]
print("calibration: settle %.3f s, run %.3f s of wall time" % (settle_wall,
      run_wall), flush=True)

rng = random.Random(seed)
points = [("settle" if i % 2 == 0 else "run", rng.choice(["INT", "TERM"]),
           rng.uniform(0.05, 0.8 if i % 2 == 0 else 0.7)) for i in range(20)]

def plant(d):
    for f in ("channels.csv", "summary.json"):
        shutil.copyfile(os.path.join(cal, f), os.path.join(d, f))

def attempt(d, phase, sig, frac):
    """Runs once, signals at the moment; (rc, stderr, where it fell)."""
    shutil.rmtree(d, ignore_errors=True)
    pr = subprocess.Popen(base + ["--output", d], stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    head = ""
    t_end = time.monotonic() + 60
    while not os.path.isdir(d) and pr.poll() is None and \
            time.monotonic() < t_end:
        time.sleep(0.0005)
    if not os.path.isdir(d):
        pr.kill()
        _, rest = pr.communicate()
        return pr.returncode, rest, "nowhere (no output folder)"
    if phase == "settle":
        plant(d)
        time.sleep(frac * settle_wall)
    else:
        line = pr.stderr.readline()
        while line and not re.search(r"settle: .*done", line):
            head += line
            line = pr.stderr.readline()
        head += line
        plant(d)
        time.sleep(frac * run_wall)
    if pr.poll() is None:
        pr.send_signal(signal.SIGINT if sig == "INT" else signal.SIGTERM)
    try:
        _, rest = pr.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        pr.kill()
        _, rest = pr.communicate()
        return "hang", head + rest, "hang"
    err = head + rest
    where = ("settle" if "interrupted while settling" in err else
             "run" if re.search(r"interrupted at t = ", err) else
             "after the end" if pr.returncode == 0 else "unknown")
    return pr.returncode, err, where

def result_ok(d, err):
    """Why the run's result in d is not complete, or None."""
    try:
        s = json.load(open(d + "/summary.json"))
        rows = list(csv.reader(open(d + "/channels.csv")))
        if s["status"] != "interrupted":
            return "status %s" % s["status"]
        if not (len(rows) - 1 == s["rows"] >= 1):
            return "%d CSV rows, summary %d" % (len(rows) - 1, s["rows"])
        for r in rows[1:]:
            if len(r) != len(rows[0]) or \
                    not all(math.isfinite(float(v)) for v in r):
                return "a short or non-finite row"
        t = float(re.search(r"interrupted at t = (\S+) s", err).group(1))
        if float(rows[-1][0]) > t + 1e-9:
            return "a row at t = %s after the interruption at %g" % (
                rows[-1][0], t)
        if s["rows"] == json.load(open(cal + "/summary.json"))["rows"]:
            return "as many rows as the whole run"
    except Exception as e:  # noqa: BLE001 (any parse failure is the answer)
        return "unreadable: %r" % e
    return None

t0 = time.monotonic()
for i, (phase, sig, frac) in enumerate(points):
    d = os.path.join(work, "p%02d" % i)
    name = "#%d SIG%s in the %s at %.2f of it" % (i, sig, phase, frac)
    for tries in range(3):
        rc, err, where = attempt(d, phase, sig, frac)
        if where == phase or where in ("unknown", "hang") or \
                where.startswith("nowhere"):
            break
        frac /= 3
        print("     %s fell %s; again at %.2f" % (name, where, frac))
        name += " (again at %.2f)" % frac
    why = []
    want = 130 if sig == "INT" else 143
    if where != phase:
        why.append("fell in %s" % where)
    if rc != want:
        why.append("exit %s, expected %d" % (rc, want))
    if "by SIG" + sig not in err:
        why.append("the message does not name SIG" + sig)
    if where == "settle":
        left = [f for f in ("channels.csv", "summary.json")
                if os.path.exists(os.path.join(d, f))]
        if left:
            why.append("left %s (this run's or the earlier one)" % left)
        if not re.search(r"nothing recorded \(an earlier result in .* was "
                         r"removed\)", err):
            why.append("no 'nothing recorded' message")
    elif where == "run":
        r = result_ok(d, err)
        if r:
            why.append(r)
    tmp = [f for _, _, fs in os.walk(d) for f in fs if ".tmp" in f]
    if tmp:
        why.append("temporary files %s" % tmp)
    last = err.strip().splitlines()[-1] if err.strip() else ""
    if why:
        bad("%s: %s; stderr: %s" % (name, "; ".join(why), err[-600:]))
    else:
        ok("%s: %s" % (name, last[:150]))
print("%.1f s" % (time.monotonic() - t0))
print("%d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
PY
