#!/usr/bin/env bash
# sidcar sweep on this machine (issue 17): a point is exactly a `sidcar
# run --set` (byte-identical channels.csv); the design (full factorial,
# first parameter slowest; a seeded Latin hypercube, one point a stratum);
# metrics and sensitivities against their definitions computed here from
# the points' own files; resume (nothing rerun, then only the points whose
# values changed); each status as a row (ok, diverged, failed, timeout);
# bad specs and options exit 2 with file:line or the option.
# sweep.h5 holds the same table as sweep.csv (read with h5py); a point run
# again starts from its own settled state, only when it was made for it.
# Usage: local.sh SIDCAR_EXE SOURCE_DIR WORKDIR SYSTEM_PYTHON3
set -u
exe=$1 src=$2 work=$3 py=${4:-/usr/bin/python3}
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sc_work_dir "$work"
work=$(cd "$work" && pwd)
src=$(cd "$src" && pwd)
t=$src/tests/sweep
spec=$t/mount_rig_sweep.yaml
physics() { sed -E 's/,[^,]*,[^,]*$//' "$1"; }

# 1. The 8-point factorial, two at a time.
"$exe" sweep "$spec" --jobs 2 --output "$work/a" > "$work/a.out" 2>&1
rc=$?
[[ $rc -eq 0 ]] && grep -q "8 points: 8 ok" "$work/a.out" \
  && ok "8 points with --jobs 2: exit 0, all ok" || bad "sweep: rc $rc: $(tail -n 3 "$work/a.out")"

# sweep.h5: the same table, exact doubles where the CSV has 9 digits.
"$py" - "$work/a" <<'PY' && ok "sweep.h5 = sweep.csv: parameters (values and the --set names), statuses, metrics, measured wall times apart" || bad "sweep.h5 check"
import csv, math, sys
import h5py
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/sweep.csv")))
with h5py.File(d + "/sweep.h5", "r") as f:
    assert list(f["point"][:]) == list(range(len(rows)))
    assert [s for s in f.attrs["status"]] == [r["status"] for r in rows]
    assert list(f["parameters/k_engine"].attrs["sets"]) == ["mount_engine.z.k"]
    assert list(f["parameters/loss"].attrs["sets"]) == ["mount_engine.z.loss", "mount_gearbox.z.loss"]
    for name in ("k_engine", "loss"):
        ds = f["parameters/" + name]
        assert list(ds.attrs["values"]) == [r[name] for r in rows], name
        assert all(v == float(r[name]) for v, r in zip(ds[:], rows)), name
    for m in ("engine_z_rms", "engine_z_std", "engine_z_peak", "block_z_p2p", "settle_s"):
        for v, r in zip(f["metrics/" + m][:], rows):
            assert abs(v - float(r[m])) <= 5e-9 * abs(v) + 1e-300, (m, v, r[m])
    walls = f.attrs["measured_wall_s"]
    assert all(abs(w - float(r["wall_s"])) <= 5e-4 for w, r in zip(walls, rows))
PY

# A point is exactly its run: point 5 (k 2.5e5, loss 0.3) by hand.
"$exe" run "$src/vehicles/mount_rig.urdf" --shake-freq 12 --shake-amp 5e-4 \
  --shake-ramp 0.2 --duration 1 --set mount_engine.z.k=250000 \
  --set mount_engine.z.loss=0.3 --set mount_gearbox.z.loss=0.3 --quiet \
  --output "$work/by_hand" > /dev/null 2>&1
cmp -s "$work/by_hand/channels.csv" "$work/a/points/p0005/channels.csv" \
  && ok "point 5's channels.csv = sidcar run --set of its values, byte for byte" \
  || bad "point 5 differs from its run by hand"

# The table, the metrics and the sensitivities against their definitions,
# from the points' own channels.csv and summary.json.
python3 - "$work/a" <<'PY' && ok "sweep.csv: design order, overrides, metrics (window rms, std, p2p; peak, settle from the summary) and sensitivities (least squares of the logs) as defined" || bad "table check"
import csv, json, math, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/sweep.csv")))
head = open(d + "/sweep.csv").readline().strip().split(",")
assert head == ["point", "k_engine", "loss", "status", "engine_z_rms",
                "engine_z_std", "engine_z_peak", "block_z_p2p", "settle_s",
                "wall_s", "host"], head
ks = ["150000", "200000", "250000", "300000"]
for i, r in enumerate(rows):
    assert r["point"] == str(i) and r["status"] == "ok"
    assert r["k_engine"] == ks[i // 2] and r["loss"] == ["0.1", "0.3"][i % 2], r
    p = "%s/points/p%04d/" % (d, i)
    s = json.load(open(p + "summary.json"))
    assert s["overrides"] == {"mount_engine.z.k": r["k_engine"],
        "mount_engine.z.loss": r["loss"], "mount_gearbox.z.loss": r["loss"]}
    c = list(csv.DictReader(open(p + "channels.csv")))
    f = [float(x["mount_engine.z_force[N]"]) for x in c
         if 0.5 <= float(x["t[s]"]) <= 1.0]
    z = [float(x["block.com_z[m]"]) for x in c if 0.5 <= float(x["t[s]"]) <= 1.0]
    mean = sum(f) / len(f)
    want = {"engine_z_rms": math.sqrt(sum(v * v for v in f) / len(f)),
            "engine_z_std": math.sqrt(sum((v - mean) ** 2 for v in f) / len(f)),
            "engine_z_peak": s["channels"]["mount_engine.z_force[N]"]["peak"],
            "block_z_p2p": max(z) - min(z),
            "settle_s": s["settle"]["simulated_s"]}
    for k, v in want.items():
        # 9 significant digits in both files
        assert abs(float(r[k]) - v) <= 1e-8 * abs(v) + 1e-12, (i, k, r[k], v)
# d ln m / d ln p: least squares of ln m = c + b1 ln k + b2 ln loss
sens = {r["metric"]: r for r in csv.DictReader(open(d + "/sensitivities.csv"))}
for m in ["engine_z_rms", "engine_z_std", "engine_z_peak", "block_z_p2p", "settle_s"]:
    X = [[1.0, math.log(float(r["k_engine"])), math.log(float(r["loss"]))] for r in rows]
    y = [math.log(float(r[m])) for r in rows]
    A = [[sum(X[n][i] * X[n][j] for n in range(8)) for j in range(3)] for i in range(3)]
    b = [sum(X[n][i] * y[n] for n in range(8)) for i in range(3)]
    for i in range(3):  # Gauss-Jordan on the normal equations
        for j in range(3):
            if j != i:
                q = A[j][i] / A[i][i]
                A[j] = [a - q * e for a, e in zip(A[j], A[i])]
                b[j] -= q * b[i]
    x = [b[i] / A[i][i] for i in range(3)]
    got = sens[m]
    assert got["points"] == "8", got
    for name, want in [("k_engine", x[1]), ("loss", x[2])]:
        assert abs(float(got[name]) - want) <= 1e-6 * max(1.0, abs(want)), (m, name, got[name], want)
PY
for m in engine_z_rms engine_z_std engine_z_peak block_z_p2p settle_s; do
  [[ -s $work/a/plots/$m.png ]] || bad "no plot $m.png"
done
ok "a plot a metric in plots/"

# 2. Resume: nothing to run again, the same table; then a changed level
# reruns only its 4 points.
"$exe" sweep "$spec" --output "$work/a" > "$work/a2.out" 2>&1
rc=$?
[[ $rc -eq 0 ]] && grep -q "8 points, 8 done before, 0 to run" "$work/a2.out" \
  && ok "run again: 8 done before, 0 to run" || bad "resume: rc $rc: $(head -n 1 "$work/a2.out")"
changed=$work/changed.yaml
sed -e 's/values: \[0.1, 0.3\]/values: [0.1, 0.35]/' \
    -e "s|model: ../../vehicles/mount_rig.urdf|model: $src/vehicles/mount_rig.urdf|" "$spec" > "$changed"
"$exe" sweep "$changed" --output "$work/a" > "$work/a3.out" 2>&1
rc=$?
[[ $rc -eq 0 ]] && grep -q "8 points, 4 done before, 4 to run" "$work/a3.out" \
  && [[ $(grep -c ',0.35,ok,' "$work/a/sweep.csv") -eq 4 ]] \
  && ok "one level changed: only its 4 points run again" || bad "changed level: rc $rc: $(head -n 1 "$work/a3.out")"

# The points' settled states (issue 17): each run saved its state after the
# settle; a point run again starts from it only when the state was made for
# exactly that point (settled.key: its arguments, the model's and the
# scenario's hashes), and its result is byte-identical to the settled run.
opts() { "$py" -c 'import json,sys; print(" ".join(json.load(open(sys.argv[1]))["options"]))' "$1"; }
[[ -s $work/a/points/p0001/settled.state ]] && opts "$work/a/points/p0001/summary.json" | grep -q -- "--save-state" \
  && ok "a changed point settled again and saved its state" || bad "no settled.state or --save-state for p0001"
cp "$work/a/points/p0000/channels.csv" "$work/p0000_settled.csv"
cp "$work/a/points/p0002/channels.csv" "$work/p0002_settled.csv"
rm "$work/a/points/p0000/summary.json" "$work/a/points/p0002/summary.json"
echo "something else" >> "$work/a/points/p0002/settled.key"
"$exe" sweep "$changed" --output "$work/a" > "$work/a4.out" 2>&1
rc=$?
[[ $rc -eq 0 ]] && grep -q "8 points, 6 done before, 2 to run" "$work/a4.out" \
  && opts "$work/a/points/p0000/summary.json" | grep -q -- "--initial-state" \
  && cmp -s "$work/a/points/p0000/channels.csv" "$work/p0000_settled.csv" \
  && ok "a point run again starts from its own settled state: channels.csv byte-identical" \
  || bad "state reuse: rc $rc: $(head -n 1 "$work/a4.out")"
opts "$work/a/points/p0002/summary.json" | grep -q -- "--save-state" \
  && cmp -s "$work/a/points/p0002/channels.csv" "$work/p0002_settled.csv" \
  && ok "a state whose key differs is not used: the point settles again (same result)" \
  || bad "a state with another key was used"

# --collect merges again (exit 0, the same table); not once the spec has
# changed since the plan.
cp "$work/a/sweep.csv" "$work/a_before.csv"
"$exe" sweep --collect "$work/a" > /dev/null 2>&1
rc=$?
[[ $rc -eq 0 ]] && cmp -s <(physics "$work/a/sweep.csv") <(physics "$work/a_before.csv") \
  && ok "--collect of a finished sweep: exit 0, the same table" || bad "--collect: rc $rc"
echo "# edited" >> "$changed"
"$exe" sweep --collect "$work/a" > /dev/null 2> "$work/collect.err"
rc=$?
[[ $rc -eq 2 ]] && grep -q "changed.yaml changed since the sweep in .* was planned" "$work/collect.err" \
  && ok "--collect after the spec changed: exit 2, says so" || bad "--collect changed: rc $rc: $(cat "$work/collect.err")"

# 3. Statuses: ok, diverged, failed in one sweep, each a row; exit 1.
"$exe" sweep "$t/statuses.yaml" --output "$work/st" > "$work/st.out" 2>&1
rc=$?
[[ $rc -eq 1 ]] && physics "$work/st/sweep.csv" | diff -q - <(printf '%s\n' \
  "point,k_rot,status,z_peak" "0,10,ok,1" "1,0.01,diverged," "2,1e+12,failed,") > /dev/null \
  && ok "ok, diverged and failed points are rows with their status; exit 1" \
  || bad "statuses: rc $rc: $(cat "$work/st/sweep.csv")"

# A point past --timeout: stopped, status timeout.
"$exe" sweep "$t/mount_rig_long.yaml" --timeout 0.5 --output "$work/to" > "$work/to.out" 2>&1
rc=$?
[[ $rc -eq 1 ]] && grep -q '^0,200000,timeout,' "$work/to/sweep.csv" \
  && ok "--timeout 0.5 on a 20000 s run: status timeout, exit 1" \
  || bad "timeout: rc $rc: $(cat "$work/to/sweep.csv")"

# SIGINT to the sweep: the running point stops, the table is written with
# it interrupted; exit 130.
"$exe" sweep "$t/mount_rig_long.yaml" --output "$work/int" > "$work/int.out" 2>&1 &
pid=$!
for _ in $(seq 100); do [[ -e $work/int/points/p0000/run.log ]] && break; sleep 0.05; done
sleep 0.5
kill -INT $pid
wait $pid
rc=$?
[[ $rc -eq 130 ]] && grep -q '^0,200000,interrupted,' "$work/int/sweep.csv" \
  && ok "SIGINT: the point interrupted in the table, exit 130" \
  || bad "SIGINT: rc $rc: $(cat "$work/int/sweep.csv" 2>&1)"

# 4. The Latin hypercube: the same seed the same points, one in each of the
# 6 strata of each parameter (log strata for the stiffness); a glob sets
# both top mounts' vertical loss.
"$exe" sweep "$t/mount_rig_lhs.yaml" --output "$work/lhs1" > /dev/null 2>&1
"$exe" sweep "$t/mount_rig_lhs.yaml" --output "$work/lhs2" --jobs 2 > /dev/null 2>&1
sed 's/seed: 3/seed: 4/' "$t/mount_rig_lhs.yaml" | \
  sed "s|model: ../../vehicles/mount_rig.urdf|model: $src/vehicles/mount_rig.urdf|" > "$work/lhs_seed4.yaml"
"$exe" sweep "$work/lhs_seed4.yaml" --output "$work/lhs3" > /dev/null 2>&1
python3 - "$work" <<'PY' && ok "Latin hypercube: seeded (same seed same table, another seed another), one point a stratum; the glob sets mount_engine.z.loss and mount_gearbox.z.loss" || bad "lhs check"
import csv, json, math, sys
w = sys.argv[1]
a, b, c = (open(w + "/lhs%d/sweep.csv" % i).read() for i in (1, 2, 3))
strip = lambda t: [",".join(l.split(",")[:-2]) for l in t.splitlines()]
assert strip(a) == strip(b) and strip(a) != strip(c)
rows = list(csv.DictReader(open(w + "/lhs1/sweep.csv")))
assert len(rows) == 6 and all(r["status"] == "ok" for r in rows)
k = sorted(int(6 * (math.log(float(r["k_engine"])) - math.log(1e5)) / (math.log(4e5) - math.log(1e5))) for r in rows)
l = sorted(int(6 * (float(r["loss"]) - 0.05) / 0.3) for r in rows)
assert k == list(range(6)) and l == list(range(6)), (k, l)
s = json.load(open(w + "/lhs1/points/p0000/summary.json"))
assert sorted(s["overrides"]) == ["mount_engine.z.k", "mount_engine.z.loss", "mount_gearbox.z.loss"], s["overrides"]
PY

# 5. Bad specs: exit 2, the spec's file:line and what is wrong, nothing run.
bad_spec() {
  local what=$1 pattern=$2 body=$3
  printf '%s\n' "$body" > "$work/bad.yaml"
  rm -rf "$work/bad"
  "$exe" sweep "$work/bad.yaml" --output "$work/bad" > /dev/null 2> "$work/bad.err"
  local rc=$?
  if [[ $rc -eq 2 && ! -e $work/bad/points ]] && grep -q -- "$pattern" "$work/bad.err"; then
    ok "bad spec, $what: exit 2, '$pattern'"
  else
    bad "bad spec, $what: rc $rc: $(cat "$work/bad.err")"
  fi
}
M="model: $src/vehicles/mount_rig.urdf"
P='parameters:
  k: {set: mount_engine.z.k, values: [2e5]}'
X='metrics:
  f: {channel: "mount_engine.z_force[N]", stat: rms}'
bad_spec "unknown key" "bad.yaml:1: sweep spec: unknown key 'modle'" "modle: x.urdf"
bad_spec "no model file" "bad.yaml:1: model 'nope.urdf': no such file" "model: nope.urdf
$P
$X"
bad_spec "a --set name that matches nothing" "bad.yaml:3: parameter 'k', point 0: option --set mount_foo.z.k=200000: unknown element" "$M
parameters:
  k: {set: mount_foo.z.k, values: [2e5]}
$X"
bad_spec "a value the model refuses" "bad.yaml:3: parameter 'k', point 1: option --set mount_engine.z.k=-1: .*'k' must be >= 0" "$M
parameters:
  k: {set: mount_engine.z.k, values: [1, -1]}
$X"
bad_spec "a glob that matches nothing" "bad.yaml:4: parameter 'k': 'mount_\*.w.k' matches no attribute" "$M
parameters:
  k:
    set: 'mount_*.w.k'
    values: [1]
$X"
bad_spec "a column the run does not record" "bad.yaml:5: metric 'f': 'mount_engine.w_force\[N\]' is not a column" "$M
$P
metrics:
  f: {channel: 'mount_engine.w_force[N]', stat: rms}"
bad_spec "a measured summary field" "bad.yaml:5: metric 'w': summary field 'measured.wall_time_s' is not one of" "$M
$P
metrics:
  w: {summary: measured.wall_time_s}"
bad_spec "an unknown stat" "bad.yaml:5: metric 'f': stat is one of" "$M
$P
metrics:
  f: {channel: 'mount_engine.z_force[N]', stat: median}"
bad_spec "a window backwards" "bad.yaml:5: metric 'f': window needs 0 <= t0 < t1" "$M
$P
metrics:
  f: {channel: 'mount_engine.z_force[N]', stat: rms, window: [1, 0.5]}"
bad_spec "a range of one step" "bad.yaml:3: steps must be a whole number from 2 to 10000" "$M
parameters:
  k: {set: mount_engine.z.k, range: {from: 1, to: 2, steps: 1}}
$X"
bad_spec "bounds in a factorial" "bad.yaml:3: parameter 'k': bounds are for design lhs" "$M
parameters:
  k: {set: mount_engine.z.k, bounds: [1, 2]}
$X"
bad_spec "a Latin hypercube without a seed" "bad.yaml:5: a Latin hypercube needs points and seed" "$M
$P
design:
  type: lhs
  points: 4
$X"
bad_spec "a value twice" "bad.yaml:3: parameter 'k': the value 2 is given twice" "$M
parameters:
  k: {set: mount_engine.z.k, values: [2, 2.0]}
$X"
bad_spec "not an option of sidcar run" "bad.yaml:3: run: 'shake-frequency' is not an option of sidcar run" "$M
run:
  shake-frequency: 12
$P
$X"
bad_spec "an option the sweep sets" "bad.yaml:3: run: 'output' is the sweep's to set" "$M
run:
  output: x
$P
$X"
bad_spec "not a number" "bad.yaml:3: from: 'abc' is not a finite number" "$M
parameters:
  k: {set: mount_engine.z.k, range: {from: abc, to: 2, steps: 3}}
$X"
bad_spec "a name that is no column name" "bad.yaml:3: parameter 'k,x': a name is letters, digits" "$M
parameters:
  'k,x': {set: mount_engine.z.k, values: [1]}
$X"
bad_spec "a key twice (the YAML reader)" "bad.yaml:4: key 'model' is given twice (first at line 1)" "$M
$P
$M
$X"
bad_spec "a tab (the YAML reader)" "bad.yaml:2: YAML: a tab" "$M
	parameters: x"

# Bad options: exit 2 naming the option.
bad_opt() {
  local what=$1 pattern=$2
  shift 2
  "$exe" sweep "$@" > /dev/null 2> "$work/opt.err"
  local rc=$?
  [[ $rc -eq 2 ]] && grep -q -- "$pattern" "$work/opt.err" \
    && ok "bad option, $what: exit 2, '$pattern'" || bad "bad option, $what: rc $rc: $(cat "$work/opt.err")"
}
bad_opt "--no-wait alone" "option --no-wait needs --slurm" "$spec" --no-wait
bad_opt "--jobs 0" "option --jobs must be from 1 to 1024" "$spec" --jobs 0
bad_opt "--timeout with --slurm" "option --timeout is for points run here" "$spec" --slurm --timeout 5
bad_opt "--sbatch-arg not an option" "option --sbatch-arg: an sbatch option starts with '-'" "$spec" --slurm --sbatch-arg=time=5
bad_opt "--collect of no sweep" "plan.txt: cannot open" --collect "$work/nothing"
bad_opt "no spec" "give one SPEC.yaml"
# --slurm where there is no Slurm: exit 2, says what to install.
PATH=/nonexistent "$exe" sweep "$spec" --slurm --output "$work/noslurm" > /dev/null 2> "$work/noslurm.err"
rc=$?
[[ $rc -eq 2 ]] && grep -q "cannot run sbatch .*slurm-client, slurm-wlm" "$work/noslurm.err" \
  && ok "--slurm without sbatch: exit 2, names the packages" || bad "no sbatch: rc $rc: $(cat "$work/noslurm.err")"
sc_done
