#!/usr/bin/env bash
# The run path fuzzed with mutated numbers (issue 15): copies of small
# models in the tree get numeric attribute values replaced, drawn from a
# fixed seed (times 10^k for k in -30..300, negated, 0, 1, +-1e308, nan and
# inf literals, denormals, an overflowing literal), and each copy is run
# with `sidcar run COPY --duration 0.02`, with and without --no-settle,
# under a time limit. Whatever the numbers: never a signal or a hang (exit
# 0, 1 or 2 only) and no ODE assertion (caught, it is exit 1: the checks
# before each step must stop bad values first); exit 2 names COPY:LINE;
# exit 1 says what diverged or did not settle and names the body or
# element; exit 0 writes whole, finite rows; never a temporary file.
#
# usage: run_fuzz.sh SIDCAR_EXE SOURCE_DIR WORKDIR [RUNS [SEED]]
set -u
if [ $# -lt 3 ]; then
  echo "usage: $0 SIDCAR_EXE SOURCE_DIR WORKDIR [RUNS [SEED]]" >&2
  exit 2
fi
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sc_work_dir "$3"
exec python3 - "$1" "$2" "$3" "${4:-160}" "${5:-15}" <<'PY'
import concurrent.futures as cf
import csv, math, os, random, re, shutil, subprocess, sys, time

exe, src, work, runs, seed = sys.argv[1:4] + [int(sys.argv[4]), int(sys.argv[5])]
models = ["vehicles/mount_rig.urdf", "vehicles/driveline.urdf",
          "tests/sim/clutch_rig.urdf", "tests/sim/gearbox_rig.urdf",
          "tests/sim/halfshaft_rig.urdf", "tests/sim/sid_offset.urdf",
          "tests/sim/diverge.urdf", "tests/sim/free_fall.urdf"]
LIMIT_S = 20  # per run; the runs take 0.1 s (a settle that fails: ~1 s)

NUM = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
ATTR = re.compile(r'([A-Za-z_][\w:.-]*)="([^"]*)"')

def numbers(text):
    """(start, end, value) of every whole number in an attribute value."""
    out = []
    for a in ATTR.finditer(text):
        if a.group(1) in ("name", "version", "filename"):
            continue
        base = a.start(2)
        for tok in re.finditer(r"\S+", a.group(2)):
            if NUM.fullmatch(tok.group()):
                out.append((base + tok.start(), base + tok.end(), tok.group()))
    return out

def mutate(rng, v):
    x = float(v)
    kind = rng.randrange(10)
    if kind <= 2:
        k = rng.randint(-30, 300)
        return "%.17g" % (x * 10.0 ** k) if x != 0 else "1e%d" % k
    return rng.choice(["%.17g" % -x, "0", "1", "1e308", "-1e308", "nan",
                       "NaN", "inf", "-inf", "INF", "4.9e-324", "1e-310",
                       "-2.2e-308", "1e400", "%s%s" % (v, "e5")])

rng = random.Random(seed)
texts = {m: open(os.path.join(src, m)).read() for m in models}
slots = {m: numbers(t) for m, t in texts.items()}
cases = []
for i in range(runs):
    m = models[i % len(models)]
    t = texts[m]
    picks = sorted(rng.sample(slots[m], rng.choice([1, 1, 1, 2, 3])),
                   reverse=True)
    what = []
    for s, e, v in picks:
        new = mutate(rng, v)
        line = t.count("\n", 0, s) + 1
        what.append("line %d: %s -> %s" % (line, v, new))
        t = t[:s] + new + t[e:]
    settle = (i // len(models)) % 2 == 0
    cases.append((i, m, t, settle, list(reversed(what))))

def finite_rows(d):
    rows = list(csv.reader(open(d + "/channels.csv")))
    if len(rows) < 2:
        return "no rows"
    for r in rows[1:]:
        if len(r) != len(rows[0]):
            return "a short row"
        if not all(math.isfinite(float(v)) for v in r):
            return "a non-finite value"
    return None

def one(case):
    i, m, text, settle, what = case
    d = os.path.join(work, "c%03d" % i)
    os.mkdir(d)
    copy = os.path.join(d, os.path.basename(m))
    open(copy, "w").write(text)
    out = os.path.join(d, "out")
    cmd = [exe, "run", copy, "--duration", "0.02", "--quiet",
           "--output", out] + ([] if settle else ["--no-settle"])
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=LIMIT_S)
        rc, err = p.returncode, p.stderr.decode(errors="replace")
    except subprocess.TimeoutExpired as e:
        rc, err = "timeout", (e.stderr or b"").decode(errors="replace")
    wall = time.monotonic() - t0
    why = []
    if rc not in (0, 1, 2):
        why.append("exit %s (a signal, an abort or a hang)" % rc)
    elif rc == 2 and not re.search(re.escape(copy) + r":\d+: ", err):
        why.append("exit 2 without %s:LINE" % copy)
    elif rc == 1 and "ODE internal error" in err:
        why.append("ODE saw bad values (its assertion, caught)")
    elif rc == 1 and not re.search(r"diverged|static equilibrium not found",
                                   err):
        why.append("exit 1 does not say what diverged")
    elif rc == 1 and not re.search(r"(body|link|bushing|joint|element|"
                                   r"sidcar:\w+) '[^']+'", err):
        why.append("exit 1 names no body or element")
    elif rc == 0:
        bad = finite_rows(out) if os.path.exists(out + "/channels.csv") \
            else "no channels.csv"
        if bad:
            why.append("exit 0 with " + bad)
    tmp = [f for _, _, fs in os.walk(d) for f in fs if ".tmp" in f]
    if tmp:
        why.append("temporary files left: %s" % tmp)
    head = "%s%s %s" % (m, "" if settle else " --no-settle", "; ".join(what))
    msg = err.strip().splitlines()[-1][:160] if err.strip() else ""
    if not why:
        shutil.rmtree(d)
    return i, rc, wall, head, why, msg

t0 = time.monotonic()
passed = failed = 0
seen = {0: 0, 1: 0, 2: 0}
with cf.ThreadPoolExecutor(max_workers=2) as pool:
    for i, rc, wall, head, why, msg in pool.map(one, cases):
        if rc in seen:
            seen[rc] += 1
        if why:
            failed += 1
            print("FAIL #%d %s: %s (%.1f s); stderr: %s" % (i, head,
                  "; ".join(why), wall, msg))
        else:
            passed += 1
            print("ok   #%d exit %s %.2f s %s | %s" % (i, rc, wall, head, msg))
# The mutations must reach every outcome, else they test little.
for rc in (0, 1, 2):
    if seen[rc] == 0:
        failed += 1
        print("FAIL no run ended with exit %d" % rc)
print("exits: %s; %.1f s" % (seen, time.monotonic() - t0))
print("%d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
PY
