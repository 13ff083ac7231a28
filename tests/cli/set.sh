#!/usr/bin/env bash
# sidcar run / check --set NAME=VALUE (issue 17): a value set is the value
# written: channels.csv byte-identical to a run of a copy of the URDF
# edited by hand; summary.json lists the overrides; sidcar check shows
# them; a bad name or value is exit 2 naming the --set and what is wrong,
# and leaves no output folder.
# Usage: set.sh SIDCAR_EXE SOURCE_DIR WORKDIR
set -u
exe=$1 src=$2 work=$3
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sc_work_dir "$work"
rig="$src/vehicles/mount_rig.urdf"
shake=(--shake-freq 12 --shake-amp 5e-4 --duration 0.3 --quiet)

# The copy edited as a person would: mount_engine's z channel k 2e5 ->
# 2.4e5, the block's mass 150 -> 120, the shaker's lower limit.
python3 - "$rig" "$work/edited.urdf" <<'PY'
import sys
t = open(sys.argv[1]).read()
i = t.index('name="mount_engine"')
j = t.index('<channel axis="z" k="2e5"', i)
t = t[:j] + '<channel axis="z" k="2.4e5"' + t[j + len('<channel axis="z" k="2e5"'):]
i = t.index('<link name="block">')
j = t.index('<mass value="150"/>', i)
t = t[:j] + '<mass value="120"/>' + t[j + len('<mass value="150"/>'):]
assert t.count('lower="-0.05"') == 1
t = t.replace('lower="-0.05"', 'lower="-0.06"')
open(sys.argv[2], "w").write(t)
PY

sets=(--set mount_engine.z.k=2.4e5 --set link:block.mass=120 --set joint:shaker.lower=-0.06)
"$exe" run "$rig" "${shake[@]}" --output "$work/base" > /dev/null 2>&1
"$exe" run "$work/edited.urdf" "${shake[@]}" --output "$work/edited" > /dev/null 2>&1
"$exe" run "$rig" "${shake[@]}" "${sets[@]}" --output "$work/set" > /dev/null 2> "$work/set.err"
rc=$?
[[ $rc -eq 0 ]] && cmp -s "$work/set/channels.csv" "$work/edited/channels.csv" \
  && ! cmp -s "$work/set/channels.csv" "$work/base/channels.csv" \
  && ok "--set = the edited copy: channels.csv byte-identical (and not the unedited run's)" \
  || bad "--set vs edited copy: rc $rc $(cat "$work/set.err")"

python3 - "$work/set/summary.json" "$work/base/summary.json" <<'PY' \
  && ok "summary.json lists the overrides in order (none without --set)" \
  || bad "summary.json overrides"
import json, sys
s = json.load(open(sys.argv[1]))
assert list(s["overrides"].items()) == [("mount_engine.z.k", "2.4e5"),
    ("link:block.mass", "120"), ("joint:shaker.lower", "-0.06")], s["overrides"]
assert "overrides" not in json.load(open(sys.argv[2]))
PY

# A value with a blank (a vector) and a child chosen by its side: the same
# as the file saying it.
python3 - "$rig" "$work/edited2.urdf" <<'PY'
import sys
t = open(sys.argv[1]).read()
i = t.index('name="mount_gearbox"')
old = '<origin xyz="0 -0.45 0.69"'
j = t.index(old, i)
t = t[:j] + '<origin xyz="0 -0.47 0.69"' + t[j + len(old):]
old = '<stop side="compression" gap="0.006"'
j = t.index(old, i)
t = t[:j] + '<stop side="compression" gap="0.005"' + t[j + len(old):]
open(sys.argv[2], "w").write(t)
PY
"$exe" run "$work/edited2.urdf" "${shake[@]}" --output "$work/edited2" > /dev/null 2>&1
"$exe" run "$rig" "${shake[@]}" --set "mount_gearbox.origin.xyz=0 -0.47 0.69" \
  --set mount_gearbox.z.compression.gap=0.005 --output "$work/set2" > /dev/null 2>&1
cmp -s "$work/set2/channels.csv" "$work/edited2/channels.csv" \
  && ok "--set of an origin vector and a stop's gap = the edited copy" \
  || bad "--set origin / stop gap differs from the edited copy"

out=$("$exe" check "$rig" --set mount_engine.z.k=2.4e5 --set link:block.mass=120 2>&1)
[[ $? -eq 0 ]] && grep -q "z  k 240000 N/m" <<< "$out" && grep -q "block *120" <<< "$out" \
  && ok "sidcar check --set shows the values set" \
  || bad "check --set: $out"

# Bad names and values: exit 2, the --set and what is wrong, nothing left.
expect_bad() {
  local what=$1 pattern=$2
  shift 2
  "$exe" run "$rig" "${shake[@]}" --output "$work/bad" "$@" > /dev/null 2> "$work/bad.err"
  local rc=$?
  if [[ $rc -eq 2 && ! -e $work/bad ]] && grep -q -- "$pattern" "$work/bad.err"; then
    ok "$what: exit 2, '$pattern'"
  else
    bad "$what: rc $rc: $(cat "$work/bad.err")"
  fi
}
expect_bad "unknown element" "option --set mount_foo.z.k=1: unknown element: .* has no sidcar: element named 'mount_foo' (sidcar: elements: shaker, mount_engine, mount_gearbox, mount_torque_rod)" \
  --set mount_foo.z.k=1
expect_bad "unknown child" "option --set mount_engine.w.k=1: unknown element: <sidcar:bushing> 'mount_engine' (line [0-9]*) has no child 'w' (children: origin, x, y, z, rx+ry+rz)" \
  --set mount_engine.w.k=1
expect_bad "unknown attribute of a sidcar: element" "option --set mount_engine.z.kk=1: .*mount_rig.urdf:[0-9]*: .*unknown attribute 'kk' (known: axis, k, loss" \
  --set mount_engine.z.kk=1
expect_bad "unknown attribute of a link" "option --set link:block.foo=1: unknown attribute: <link>" \
  --set link:block.foo=1
expect_bad "not a number" "option --set mount_engine.z.k=abc: .*mount_rig.urdf:[0-9]*: .*'k': 'abc' is not a number" \
  --set mount_engine.z.k=abc
expect_bad "out of range" "option --set mount_engine.z.loss=-0.1: .*'loss' must be >= 0" \
  --set mount_engine.z.loss=-0.1
expect_bad "a negative mass" "option --set link:block.mass=-3: .*'value' must be >= 0" \
  --set link:block.mass=-3
expect_bad "a vector short of a number" "option --set mount_engine.origin.xyz=0 1: .*expected 3 numbers, got 2" \
  --set "mount_engine.origin.xyz=0 1"
expect_bad "unknown link" "option --set link:blk.mass=1: unknown element: .* has no link named 'blk' (named: world, frame, block)" \
  --set link:blk.mass=1
expect_bad "unknown kind" "option --set bogus:x.k=1: .* has no <sidcar:bogus> element" \
  --set bogus:x.k=1
expect_bad "no attribute" "option --set mount_engine=1: NAME is ELEMENT.ATTRIBUTE" \
  --set mount_engine=1
expect_bad "not NAME=VALUE" "option --set: 'mount_engine.z.k' is not NAME=VALUE" \
  --set mount_engine.z.k
expect_bad "the name" "option --set mount_engine.name=m: the name identifies the element" \
  --set mount_engine.name=m
expect_bad "one attribute twice" "option --set link:block.inertial.mass.value=2: sets the same attribute as --set link:block.mass" \
  --set link:block.mass=1 --set link:block.inertial.mass.value=2
expect_bad "a control character" "option --set mount_engine.z.k=.*: bad value: it holds a control character" \
  --set "mount_engine.z.k=1$(printf '\t')"
"$exe" check "$rig" --set mount_engine.z.k=abc > /dev/null 2> "$work/check.err"
[[ $? -eq 2 ]] && grep -q "sidcar check: option --set mount_engine.z.k=abc: " "$work/check.err" \
  && ok "check --set with a bad value: exit 2 naming it" || bad "check --set bad: $(cat "$work/check.err")"
sc_done
