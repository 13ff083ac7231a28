#!/usr/bin/env bash
# sidcar run through the command line: outputs, determinism, divergence,
# bad input. Usage: run_cli.sh SIDCAR_EXE SOURCE_DIR WORKDIR
set -u
exe=$1 src=$2 work=$3
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sc_work_dir "$work"
rig="$src/vehicles/mount_rig.urdf"
args=(--duration 0.3 --shake-freq 12 --shake-amp 5e-4 --record-every 20)

# A shaken run writes both files; the mount channels are named.
"$exe" run "$rig" "${args[@]}" --output "$work/a" > "$work/a.out" 2> "$work/a.err"
rc=$?
[[ $rc -eq 0 ]] && ok "run exits 0" || bad "run exits $rc: $(cat "$work/a.err")"
[[ -s $work/a/channels.csv && -s $work/a/summary.json ]] \
  && ok "channels.csv and summary.json written" || bad "outputs missing"
header=$(head -n 1 "$work/a/channels.csv")
[[ $header == t\[s\],* ]] && ok "first column is t[s]" || bad "header: ${header:0:60}"
nmount=$(tr ',' '\n' <<<"$header" | grep -c '^mount_.*\[N\]$')
[[ $nmount -ge 18 ]] && ok "mount force columns ($nmount)" || bad "mount columns: $nmount"
rows=$(($(wc -l < "$work/a/channels.csv") - 1))
[[ $rows -eq 151 ]] && ok "151 rows (t = 0 and every 20 of 3000 steps)" || bad "rows: $rows"
grep -q '"real_time_factor"' "$work/a/summary.json" && grep -q '"static"' "$work/a/summary.json" \
  && ok "summary has run facts and channel statistics" || bad "summary content"
python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$work/a/summary.json" 2>/dev/null \
  && ok "summary.json is valid JSON" || bad "summary.json does not parse"

# Deterministic: the same inputs give the same bytes (the summary's
# `measured` object, wall times and host, is the only part that is
# measured, not computed: it is the last member, and nothing else differs).
# (The rerun writes to the same folder: the options are in the summary.)
cp -r "$work/a" "$work/a_first"
"$exe" run "$rig" "${args[@]}" --output "$work/a" > /dev/null 2>&1
mkdir -p "$work/b" && cp "$work/a/channels.csv" "$work/a/summary.json" "$work/b/"
cp "$work/a_first/channels.csv" "$work/a_first/summary.json" "$work/a/"
cmp -s "$work/a/channels.csv" "$work/b/channels.csv" \
  && ok "channels.csv byte-identical on rerun" || bad "channels.csv differs"
python3 - "$work/a/summary.json" "$work/b/summary.json" <<'PY' \
  && ok "summary.json identical but for its measured object" || bad "summary.json differs"
import json, sys
def computed(path):
    text = open(path).read()
    cut = text.index(',\n  "measured": {')
    m = json.loads(text)["measured"]
    assert set(m) == {"load_wall_s", "settle_wall_s", "wall_time_s", "real_time_factor", "host"}, m
    return text[:cut]
a, b = computed(sys.argv[1]), computed(sys.argv[2])
sys.exit(0 if a == b else 1)
PY

# What the run was, in summary.json: tool version, the model's content
# hash (FNV-1a 64, recomputed here), the options as given, dt, the settle;
# each column's signed extremes and their times are the CSV's.
python3 - "$work/a/summary.json" "$work/a/channels.csv" "$rig" "${args[@]}" --output "$work/a" <<'PY' \
  && ok "summary.json says what the run was; extremes match the CSV" || bad "summary.json run facts"
import csv, json, sys
summ, chan, model, argv = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
d = json.load(open(summ))
h = 1469598103934665603
for b in open(model, "rb").read():
    h = ((h ^ b) * 1099511628211) % 2**64
assert d["model_file"] == {"path": model, "fnv1a64": "%016x" % h}, d["model_file"]
assert d["options"] == [model] + argv, d["options"]
assert d["tool"]["name"] == "sidcar" and d["tool"]["version"], d["tool"]
assert d["dt_s"] == 1e-4 and d["duration_s"] == 0.3 and d["record_every"] == 20
assert d["settle"]["done"] and 0 < d["settle"]["simulated_s"] < 30
assert d["settle"]["residual_speed"] < 1e-6
rows = list(csv.reader(open(chan)))
head, data = rows[0], [[float(v) for v in r] for r in rows[1:]]
for j, name in enumerate(head[1:], 1):
    col = [r[j] for r in data]
    c = d["channels"][name]
    i_max, i_min = col.index(max(col)), col.index(min(col))
    assert abs(c["max"] - col[i_max]) <= 1e-8 * max(1.0, abs(col[i_max])), name
    assert abs(c["min"] - col[i_min]) <= 1e-8 * max(1.0, abs(col[i_min])), name
    assert c["max_t"] == data[i_max][0] and c["min_t"] == data[i_min][0], name
PY

# sidcar check lists what a run takes and records: its inputs (the
# shaker's drive, with unit and range) and, with --channels, exactly the
# columns of channels.csv.
"$exe" check "$rig" --channels > "$work/check.out" 2>&1
python3 - "$work/check.out" "$work/a/channels.csv" <<'PY' \
  && ok "check lists the inputs and the recorded channels" || bad "check's lists: $(tail -3 "$work/check.out")"
import sys
lines = open(sys.argv[1]).read().split("\n")
header = open(sys.argv[2]).readline().strip().split(",")
i = next(k for k, l in enumerate(lines) if l.startswith("channels "))
assert lines[i].split()[1] == str(len(header)), lines[i]
assert [l.strip() for l in lines[i + 1:i + 1 + len(header)]] == header
assert any(l.split()[:3] == ["drive.shaker", "[m]", "-inf"] for l in lines), "drive.shaker"
assert any(l.startswith("inputs ") for l in lines)
PY

# Progress on stderr (not a terminal here: a line every 2 s of wall time
# and each phase's last): the settle's end, then the run's end; --quiet
# shows none.
grep -q '^sidcar run: settle: .* s simulated, fastest body .*, done$' "$work/a.err" \
  && grep -q '^sidcar run: run: 0.3 / 0.3 s (100 %)' "$work/a.err" \
  && ok "progress lines: settle, then run" || bad "progress: $(cat "$work/a.err")"
"$exe" run "$rig" "${args[@]}" --quiet --output "$work/q" > /dev/null 2> "$work/q.err"
[[ $? -eq 0 && ! -s $work/q.err ]] && ok "--quiet: nothing on stderr" \
  || bad "--quiet: $(cat "$work/q.err")"

# A model that does not settle: exit 1, the moving link named, and what
# to try.
"$exe" run "$src/tests/sim/free_fall.urdf" --duration 0.1 --quiet \
  --output "$work/free" > /dev/null 2> "$work/free.err"
rc=$?
[[ $rc -eq 1 ]] && grep -q "link 'bob' still moves" "$work/free.err" \
  && grep -q "Try: hold what is free at t = 0 (brakes, a gear, a clutch" "$work/free.err" \
  && grep -q -- "--no-settle" "$work/free.err" \
  && ok "no static equilibrium: the link and what to try" \
  || bad "no equilibrium (rc $rc): $(cat "$work/free.err")"

# A diverging run: exit 1, message with time and element, rows kept.
"$exe" run "$src/tests/sim/diverge.urdf" --no-settle --dt 1e-3 --duration 1 \
  --torque-link mass --torque-mean 1e4 \
  --output "$work/d" > /dev/null 2> "$work/d.err"
rc=$?
[[ $rc -eq 1 ]] && ok "divergence exits 1" || bad "divergence exits $rc"
grep -q 't = .* s:' "$work/d.err" && grep -q 'diverged' "$work/d.err" \
  && grep -Eq "too_stiff|'mass'" "$work/d.err" \
  && ok "divergence message names time and element" || bad "message: $(cat "$work/d.err")"
drows=$(($(wc -l < "$work/d/channels.csv" 2>/dev/null || echo 0) - 1))
[[ $drows -ge 1 ]] && grep -q '"diverged"' "$work/d/summary.json" \
  && ok "rows up to the divergence kept ($drows)" || bad "no rows kept"

# Bad input: exit 2, the message names the problem, no output directory.
expect2() { # name fragment args...
  local name=$1 frag=$2; shift 2
  "$exe" run "$@" --output "$work/x_$name" > /dev/null 2> "$work/x.err"
  local rc=$?
  if [[ $rc -eq 2 ]] && grep -q -- "$frag" "$work/x.err" && [[ ! -e $work/x_$name/channels.csv ]]; then
    ok "bad input: $name"
  else
    bad "bad input: $name (exit $rc): $(cat "$work/x.err")"
  fi
}
expect2 missing-file "nosuch.urdf" "$work/nosuch.urdf"
expect2 no-file "FILE.urdf"
expect2 negative-duration "--duration" "$rig" --duration -1
expect2 unknown-option "--bogus" "$rig" --bogus 1
expect2 unknown-drive "--shake" "$rig" --shake nosuch --shake-freq 10 --shake-amp 1e-3
expect2 amp-without-freq "--shake-freq" "$rig" --shake-amp 1e-3
expect2 bad-torque-axis "--torque-axis" "$rig" --torque-link block --torque-axis 0,0
expect2 unknown-torque-link "--torque-link" "$rig" --torque-link nosuch
expect2 massless-link "arm" "$src/tests/sim/massless.urdf"
# Frame options are checked before the settle (the car's takes seconds):
# an unknown --follow link is named, not an internal index.
t0=$(date +%s.%N)
expect2 follow-unknown "option --follow: no link 'nosuch' in" \
  "$src/vehicles/global_car.urdf" --frames "$work/ff" --follow nosuch
t1=$(date +%s.%N)
python3 -c "import sys; sys.exit(0 if $t1 - $t0 < 5 else 1)" \
  && ok "--follow checked before the settle ($(python3 -c "print(round($t1 - $t0, 2))") s)" \
  || bad "--follow checked late ($t1 - $t0 s)"
# No ffmpeg for --video (a PATH without it): exit 2 before the settle,
# and the folders the run made for its output and frames are gone again.
if grep -q "SIDCAR_HAVE_RENDER" "$src/src/cli/cmd_run.c"; then
  rm -rf "$work/nov"
  env PATH=/nonexistent "$exe" run "$rig" --duration 0.01 --output "$work/nov" \
    --frames "$work/nov/f" --video "$work/nov/v.mp4" > /dev/null 2> "$work/nov.err"
  rc=$?
  [[ $rc -eq 2 && ! -e $work/nov ]] && grep -q "ffmpeg is not installed" "$work/nov.err" \
    && ok "--video without ffmpeg: exit 2, no folder left" \
    || bad "--video without ffmpeg (exit $rc, $(ls -R "$work/nov" 2>&1)): $(cat "$work/nov.err")"
fi
# --channels: only the columns matching the globs (t first, model order),
# in the CSV and in summary.json; brackets are literal; a pattern that
# matches nothing is exit 2 before the settle.
"$exe" run "$rig" --duration 0.05 --quiet --output "$work/ch" \
  --channels 'mount_engine.z*,*.com_z[m]' > /dev/null 2> "$work/ch.err"
rc=$?
python3 - "$work/ch" <<'PY' && [[ $rc -eq 0 ]] && ok "--channels selects the columns" || bad "--channels (exit $rc): $(cat "$work/ch.err")"
import csv, json, sys
d = sys.argv[1]
h = next(csv.reader(open(d + "/channels.csv")))
want = ["t[s]"] + ["mount_engine.z" + s for s in ("[m]", "_rate[m/s]", "_spring[N]", "_damping[N]", "_force[N]", "_sid_y[m*s]")] + ["frame.com_z[m]", "block.com_z[m]"]
assert h == want, h
s = json.load(open(d + "/summary.json"))
names = list(s["channels"])
assert names == want[1:], names  # t is not a channel there
PY
expect2 channels-unmatched "option --channels: 'nosuch\*' matches no column" \
  "$rig" --channels 'mount_engine.z*,nosuch*'
# Any URDF records its joints and bodies: a plain pendulum (no sidcar
# elements) swinging from its assembled pose. Its hinge angle, its body's
# orientation and its centre of mass are three readings of one motion:
# the quaternion is the origin's tilt (0.3 rad about y) then the hinge
# angle about y, the COM hangs 0.5 m from the pivot at that angle, the
# angle is the integral of its rate, and the swing conserves energy.
"$exe" run "$src/tests/sim/pendulum.urdf" --no-settle --duration 3 \
  --record-every 10 --quiet --output "$work/pend" > /dev/null 2> "$work/pend.err"
rc=$?
python3 - "$work/pend" <<'PY' && [[ $rc -eq 0 ]] && ok "plain URDF: joint angle, body orientation and COM agree" || bad "plain URDF channels (exit $rc): $(cat "$work/pend.err")"
import csv, math, sys
rows = list(csv.reader(open(sys.argv[1] + "/channels.csv")))
h, rows = rows[0], [list(map(float, r)) for r in rows[1:]]
col = {n: i for i, n in enumerate(h)}
th = [r[col["pivot.position[rad]"]] for r in rows]
assert max(th) - min(th) > 0.5, "it swings"
integ = th[0]
for a, b in zip(rows, rows[1:]):
    integ += 0.5 * (a[col["pivot.rate[rad/s]"]] + b[col["pivot.rate[rad/s]"]]) * (b[0] - a[0])
assert abs(integ - th[-1]) < 0.01, (integ, th[-1])
for r, q in zip(rows, th):
    w, x, y, z = (r[col["bob.quat_" + c + "[-]"]] for c in "wxyz")
    a = 0.3 + q  # both rotations are about y
    assert abs(w * w + x * x + y * y + z * z - 1) < 1e-8  # 9 digits each
    s = 1 if w * math.cos(a / 2) + y * math.sin(a / 2) >= 0 else -1  # q ~ -q
    assert max(abs(s * w - math.cos(a / 2)), abs(s * y - math.sin(a / 2)), abs(x), abs(z)) < 1e-6, (w, x, y, z, a)
    cx, cz = r[col["bob.com_x[m]"]], r[col["bob.com_z[m]"]]
    assert abs(cx - (-0.5 * math.sin(a))) < 1e-6 and abs(cz - (1 - 0.5 * math.cos(a))) < 1e-6, (cx, cz, a)
PY
expect2 missing-collision-mesh "not_here.stl" "$src/tests/sim/missing_collision_mesh.urdf"
# ... while check accepts both, with a warning naming the problem.
for f in massless missing_collision_mesh; do
  "$exe" check "$src/tests/sim/$f.urdf" > /dev/null 2> "$work/c.err"
  rc=$?
  [[ $rc -eq 0 ]] && grep -q '^warning: .*'"$f"'.urdf:[0-9]*:' "$work/c.err" \
    && ok "check loads $f.urdf with a warning" || bad "check $f: exit $rc: $(cat "$work/c.err")"
done

# Scenarios: a torque step from vehicles/, and bad scenario files.
"$exe" run "$rig" --scenario "$src/vehicles/mount_rig_torque_step.yaml" \
  --duration 0.5 --output "$work/s" > /dev/null 2> "$work/s.err"
rc=$?
[[ $rc -eq 0 && -s $work/s/channels.csv ]] && ok "scenario run exits 0" \
  || bad "scenario run exits $rc: $(cat "$work/s.err")"
printf 'inputs:\n  torque.block.y: [[0, 0], [1, 5]]\n  nosuch.input: [[0, 1]]\n' > "$work/unknown.yaml"
expect2 scenario-unknown-input "unknown.yaml:3:" "$rig" --scenario "$work/unknown.yaml"
printf 'inputs:\n  torque.block.y: [[0, 0], [1, 5]\n' > "$work/syntax.yaml"
expect2 scenario-yaml-syntax "syntax.yaml:" "$rig" --scenario "$work/syntax.yaml"
printf 'inputs:\n  torque.block.y: [[0, 0], [1, 5], [0.5, 2]]\n' > "$work/order.yaml"
expect2 scenario-time-order "order.yaml:2:" "$rig" --scenario "$work/order.yaml"
printf 'inputs:\n  torque.block.y: [[0, abc]]\n' > "$work/nan.yaml"
expect2 scenario-not-a-number "nan.yaml:2:" "$rig" --scenario "$work/nan.yaml"
printf 'duration: -1\n' > "$work/dur.yaml"
expect2 scenario-negative-duration "dur.yaml:1:" "$rig" --scenario "$work/dur.yaml"
printf 'inputs:\n  torque.block.y: [[0, 0]]\n' > "$work/ok.yaml"
expect2 scenario-with-shake-option "--shake-freq" "$rig" --scenario "$work/ok.yaml" --shake-freq 10 --shake-amp 1e-3
expect2 scenario-missing-file "nosuch.yaml" "$rig" --scenario "$work/nosuch.yaml"
printf 'slope: 150\n' > "$work/slope.yaml"
expect2 scenario-slope-range "slope.yaml:1:" "$rig" --scenario "$work/slope.yaml"
printf 'slope: steep\n' > "$work/slope2.yaml"
expect2 scenario-slope-not-a-number "slope2.yaml:1:" "$rig" --scenario "$work/slope2.yaml"
expect2 slope-option-range "--slope" "$rig" --slope 250

# The driveline with its scenario: the crank_torque and spin inputs, the
# engine columns.
"$exe" run "$src/vehicles/driveline.urdf" --scenario "$src/vehicles/driveline_startup.yaml" \
  --duration 0.2 --record-every 100 --output "$work/dl" > /dev/null 2> "$work/dl.err"
rc=$?
[[ $rc -eq 0 ]] && head -n 1 "$work/dl/channels.csv" | grep -q 'engine.speed\[rpm\]' \
  && awk -F, 'NR == 3 { exit !($0 != "") }' "$work/dl/channels.csv" \
  && ok "driveline scenario runs (crank_torque, spin)" || bad "driveline run exits $rc: $(cat "$work/dl.err")"

# The clutch rig: clutch.<name> engages at 0.05 s; it locks 0.08 s later
# (I1 I2 dw / (C (I1 + I2))) with 200 J of friction work.
"$exe" run "$src/tests/sim/clutch_rig.urdf" --scenario "$src/tests/sim/clutch_engage.yaml" \
  --no-settle --output "$work/cl" > /dev/null 2> "$work/cl.err"
rc=$?
if [[ $rc -eq 0 ]] && python3 - "$work/cl/channels.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
lock = next(float(r["t[s]"]) for r in rows if r["clutch.locked[-]"] == "1")
last = rows[-1]
assert abs(lock - 0.13) < 2e-4, lock
assert abs(float(last["clutch.dissipated[J]"]) - 200.0) < 1e-6, last
assert abs(float(last["clutch.slip[rad/s]"])) < 1e-3, last
PY
then ok "clutch scenario: engages at 0.05 s, locks at 0.13 s, 200 J"
else bad "clutch scenario (rc $rc): $(cat "$work/cl.err")"; fi

# The gearbox rig: `gear` selects the sidcar:gear meshes (1, neutral, 2);
# the engaged mesh carries the input torque to the output, accelerating
# J_out: T = r J_out 1 N m / (J_in + r^2 J_out).
"$exe" run "$src/tests/sim/gearbox_rig.urdf" --scenario "$src/tests/sim/gearbox_shift.yaml" \
  --no-settle --record-every 100 --output "$work/gb" > /dev/null 2> "$work/gb.err"
rc=$?
if [[ $rc -eq 0 ]] && python3 - "$work/gb/channels.csv" <<'PY'
import csv, sys
rows = {round(float(r["t[s]"]), 4): r for r in csv.DictReader(open(sys.argv[1]))}
def at(t, k): return float(rows[t][k])
for t, e1, e2 in ((0.05, 1, 0), (0.15, 0, 0), (0.25, 0, 1)):
    assert (at(t, "first.engaged[-]"), at(t, "second.engaged[-]")) == (e1, e2), t
for t, k, r in ((0.05, "first.torque[N*m]", -0.3), (0.25, "second.torque[N*m]", -0.6)):
    want = r * 1.0 * 1.0 / (0.01 + r * r * 1.0)
    assert abs(at(t, k) - want) < 1e-6 * abs(want), (t, at(t, k), want)
assert at(0.15, "first.torque[N*m]") == 0 and at(0.15, "second.torque[N*m]") == 0
PY
then ok "gear scenario: 1st, neutral, 2nd; mesh torques"
else bad "gear scenario (rc $rc): $(cat "$work/gb.err")"; fi
printf 'inputs:\n  gear: [[0, 1], [0.1, 2.5]]\n' > "$work/gear_half.yaml"
expect2 gear-not-whole "input 'gear'" "$src/tests/sim/gearbox_rig.urdf" --scenario "$work/gear_half.yaml"

# The half-shaft rig: the shaft winds up against the braked wheel (brake =
# 1 for all, brake.brake_x = 0 overrides it): the wheel stays locked, the
# side gear's brake carries nothing, T = k twist.
"$exe" run "$src/tests/sim/halfshaft_rig.urdf" --scenario "$src/tests/sim/halfshaft_brake.yaml" \
  --no-settle --record-every 1 --output "$work/hs" > /dev/null 2> "$work/hs.err"
rc=$?
if [[ $rc -eq 0 ]] && python3 - "$work/hs/channels.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
peak = max(-float(r["halfshaft_l.twist[rad]"]) for r in rows)
assert 0.02 < peak < 0.04, peak
for r in rows[1:]:
    assert r["brake_fl.locked[-]"] == "1", r
    assert float(r["brake_x.torque[N*m]"]) == 0.0, r
    x, t = float(r["halfshaft_l.twist[rad]"]), float(r["halfshaft_l.torque[N*m]"])
    assert abs(t - float(r["halfshaft_l.twist_force[N*m]"])) < 1e-9, r
    assert abs(float(r["halfshaft_l.twist_spring[N*m]"]) - 5000 * x) < 1e-6 * 5000 * peak, r
PY
then ok "half-shaft and brake scenario: wheel locked, brake.<name> overrides brake"
else bad "half-shaft scenario (rc $rc): $(cat "$work/hs.err")"; fi

# Frames (when sidcar has the renderer): 0.2 s at 30 fps is 7 frames,
# t = 0 included; the same run gives the same bytes.
if "$exe" --help | grep -q '^  render'; then
  for k in 1 2; do
    "$exe" run "$rig" --duration 0.2 --shake-freq 12 --shake-amp 5e-4 --frames "$work/f$k" --size 320x180 \
      --arrows --output "$work/fo$k" > /dev/null 2> "$work/f.err"
  done
  n=$(ls "$work/f1" | grep -c '^frame_[0-9]\{6\}\.png$')
  [[ $n -eq 7 ]] && ok "7 frames for 0.2 s at 30 fps" || bad "frames: $n $(cat "$work/f.err")"
  same=1
  for f in "$work"/f1/*.png; do cmp -s "$f" "$work/f2/$(basename "$f")" || same=0; done
  [[ $same -eq 1 ]] && ok "frames byte-identical on rerun" || bad "frames differ"
  expect2 bad-size "--size" "$rig" --frames "$work/fx" --size 10x10
  expect2 bad-fps "--fps" "$rig" --frames "$work/fx" --fps 0
fi

sc_done
