#!/bin/bash
# sidcar modes (docs/modes.md): bad input is exit 2 (or 1 for no static
# equilibrium) with a message naming what, and no modes.json; --frames
# animates every mode; the powertrain's crank left free is a free
# mechanism. Usage: modes_cli.sh SIDCAR SOURCE_DIR WORK_DIR
sidcar=$1
src=$2
work=$3
. "$src/tests/lib.sh"
sc_work_dir "$work"
rig=$src/vehicles/mount_rig.urdf

# expect CODE PATTERN ARGS...: sidcar modes ARGS exits CODE, stderr
# matches PATTERN, and no modes.json is left in $work/out.
expect() {
  local code=$1 pattern=$2
  shift 2
  rm -rf "$work/out"
  "$sidcar" modes "$@" --output "$work/out" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  if [ "$rc" -ne "$code" ]; then
    bad "modes $*: exit $rc, expected $code: $(cat "$work/stderr")"
  elif ! grep -q -- "$pattern" "$work/stderr"; then
    bad "modes $*: message '$(cat "$work/stderr")' lacks '$pattern'"
  elif [ -e "$work/out/modes.json" ]; then
    bad "modes $*: modes.json left behind"
  else
    ok "modes $*: exit $code, $(head -c 160 "$work/stderr")"
  fi
}

expect 2 "option --body: the model has no link 'nosuch'" "$rig" --body nosuch
expect 2 "body 'frame' does not move" "$rig" --body frame
expect 2 "option --lock: the model has no joint 'nosuch'" "$rig" --lock nosuch
expect 2 "joint 'block_free' cannot be locked" "$rig" --lock block_free
expect 2 "option --crank-axis: the axis must not be 0" "$rig" --crank-axis 0,0,0
expect 2 "option --crank-axis" "$rig" --crank-axis 1,2
expect 2 "option --dt must be > 0" "$rig" --dt 0
expect 2 "option --firing-hz must be > 0" "$rig" --firing-hz -3
expect 2 "option --max-hz must be > 0" "$rig" --max-hz 0
expect 2 "option --set mount_foo.z.k=1: unknown element" "$rig" \
  --set mount_foo.z.k=1
expect 2 "give one URDF file" --body block
expect 2 "no-such.urdf" "$work/no-such.urdf"
expect 2 "no-such.yaml" "$rig" --scenario "$work/no-such.yaml"
printf 'inputs:\n  nosuch: [[0, 1]]\n' >"$work/bad_input.yaml"
expect 2 "input 'nosuch'" "$rig" --scenario "$work/bad_input.yaml"
# the crank left free: zero frequency, named
expect 2 "free mechanism.*link 'crankshaft'" "$src/vehicles/powertrain.urdf" \
  --body block --no-lock-crank
# ... counted with --free-ok (the crank's rotation on its static friction),
# and --max-hz leaves the modes above it out
rm -rf "$work/out"
if "$sidcar" modes "$src/vehicles/powertrain.urdf" --body block \
    --no-lock-crank --free-ok --max-hz 10 --output "$work/out" \
    >"$work/stdout" 2>"$work/stderr"; then
  grep -q "^1 motion of zero frequency (--free-ok)" "$work/stdout" &&
    grep -q "modes above --max-hz 10 Hz not listed" "$work/stdout" &&
    grep -q '"zero": 1,' "$work/out/modes.json" &&
    ! grep -q '"f_undamped_hz": [1-9][0-9]' "$work/out/modes.json" &&
    ok "--free-ok: the free crank counted; --max-hz 10: none above" ||
    bad "--free-ok --max-hz: $(cat "$work/stdout")"
else
  bad "--free-ok: $(cat "$work/stderr")"
fi
# nothing holds the bob: no static equilibrium (exit 1, as a run's)
expect 1 "no static equilibrium.*link 'bob'" "$src/tests/sim/free_fall.urdf"

# --frames: every mode animated, frames_per_cycle x cycles each
rm -rf "$work/out" "$work/frames"
if "$sidcar" modes "$rig" --body block --crank-axis 0,1,0 --output "$work/out" \
    --frames "$work/frames" --size 160x90 --frames-per-cycle 4 \
    >"$work/stdout" 2>"$work/stderr"; then
  n=$(ls "$work"/frames/mode_*/frame_*.png 2>/dev/null | wc -l)
  modes=$(ls -d "$work"/frames/mode_* | wc -l)
  if [ "$n" -eq 24 ] && [ "$modes" -eq 6 ]; then
    ok "--frames: 6 modes, 4 frames each"
  else
    bad "--frames: $modes modes, $n frames (expected 6, 24)"
  fi
  # a quarter cycle in, the shape is at its largest: the frame differs
  if cmp -s "$work/frames/mode_1/frame_000000.png" \
      "$work/frames/mode_1/frame_000001.png"; then
    bad "--frames: the mode does not move the model"
  else
    ok "--frames: the model moves between frames"
  fi
  grep -q "torque roll axis" "$work/stdout" && grep -q "^   6 " "$work/stdout" \
    && ok "table: six modes and the torque roll axis" \
    || bad "table: $(cat "$work/stdout")"
else
  bad "--frames: $(cat "$work/stderr")"
fi
sc_done
