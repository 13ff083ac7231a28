#!/usr/bin/env bash
# sidcar render on a small URDF written here (box, cylinder, sphere, an STL
# and an OBJ mesh, materials; one mesh missing, one unreadable .dae): a still, with
# DISPLAY unset; byte-identical twice; the warnings; bad usage (exit 2, the
# option named, no file left); --frames; --video without ffmpeg (a clear
# message, exit 2).
#
# usage: render_cli.sh SIDCAR_EXE WORK_DIR
set -u
if [ $# -ne 2 ]; then
  echo "usage: $0 SIDCAR_EXE WORK_DIR" >&2
  exit 2
fi
EXE=$1
W=$2
unset DISPLAY
rm -rf -- "$W"
mkdir -p "$W/meshes" || exit 2

passed=0
failed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
bad() { echo "FAIL $*"; failed=$((failed + 1)); }
is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; }

# A tetrahedron (ASCII STL) and a square pyramid (OBJ with a quad base).
cat > "$W/meshes/tet.stl" <<'STL'
solid tet
facet normal 0 0 0
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 0 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal 0 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 0 0 0
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid tet
STL
cat > "$W/meshes/pyramid.obj" <<'OBJ'
v -0.5 -0.5 0
v 0.5 -0.5 0
v 0.5 0.5 0
v -0.5 0.5 0
v 0 0 1
f 4 3 2 1
f 1 2 5
f 2 3 5
f 3 4 5
f 4 1 5
OBJ
echo '<COLLADA/>' > "$W/meshes/part.dae"
cat > "$W/robot.urdf" <<'URDF'
<?xml version="1.0"?>
<robot name="cli_test_bot">
  <material name="red"><color rgba="0.8 0.1 0.1 1"/></material>
  <link name="base">
    <visual>
      <origin xyz="0 0 0.3"/>
      <geometry><box size="1.2 0.6 0.3"/></geometry>
      <material name="red"/>
    </visual>
    <visual>
      <origin xyz="0.3 0 0.6"/>
      <geometry><mesh filename="meshes/tet.stl" scale="0.3 0.3 0.3"/></geometry>
      <material name="green"><color rgba="0.1 0.7 0.2 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.3 0 0.45"/>
      <geometry><mesh filename="meshes/pyramid.obj" scale="0.3 0.3 0.4"/></geometry>
    </visual>
    <visual>
      <geometry><mesh filename="meshes/gone.stl"/></geometry>
    </visual>
    <visual>
      <geometry><mesh filename="meshes/part.dae"/></geometry>
    </visual>
  </link>
  <link name="wheel">
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.15" length="0.08"/></geometry>
      <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
  </link>
  <link name="head">
    <visual>
      <geometry><sphere radius="0.12"/></geometry>
      <material name="blue"><color rgba="0.2 0.3 0.9 1"/></material>
    </visual>
  </link>
  <joint name="wheel_joint" type="continuous">
    <parent link="base"/><child link="wheel"/>
    <origin xyz="0.4 0.35 0.15"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="head_joint" type="fixed">
    <parent link="base"/><child link="head"/>
    <origin xyz="0 0 0.6"/>
  </joint>
</robot>
URDF

# expect NAME CODE ARGS...: runs sidcar render ARGS; stderr in $W/err.
expect() {
  local name=$1 code=$2
  shift 2
  "$EXE" render "$@" >"$W/out" 2>"$W/err"
  local rc=$?
  if [ $rc -eq "$code" ]; then
    ok "$name: exit $rc"
    return 0
  fi
  bad "$name: exit $rc, expected $code: $(head -c 300 "$W/err")"
  return 1
}

if expect "still" 0 "$W/robot.urdf" --output "$W/a.png" --size 480x270; then
  is_png "$W/a.png" && ok "still is a PNG" || bad "still is not a PNG"
  grep -q "gone.stl" "$W/err" && ok "missing mesh: warning" ||
    bad "no warning for the missing mesh: $(cat "$W/err")"
  grep -q "part.dae: not read: " "$W/err" && ok "unreadable .dae: warning" ||
    bad "no warning for the unreadable .dae mesh: $(cat "$W/err")"
  [ "$(grep -c "warning:" "$W/err")" -eq 2 ] && ok "two warnings, once each" ||
    bad "expected 2 warnings: $(cat "$W/err")"
fi
if expect "still again" 0 "$W/robot.urdf" --output "$W/b.png" --size 480x270; then
  cmp -s "$W/a.png" "$W/b.png" && ok "byte-identical" || bad "the two stills differ"
fi
expect "fixed camera, fxaa" 0 "$W/robot.urdf" --output "$W/c.png" \
  --size 320x200 --eye 2,1.5,1 --target 0,0,0.3 --aa fxaa --slope 5
expect "follow camera" 0 "$W/robot.urdf" --output "$W/d.png" --size 320x200 \
  --follow wheel --distance 2 --no-shadow --no-text

# Bad usage: exit 2, the option named, no output left behind.
usage() {
  local name=$1 needle=$2
  shift 2
  if expect "$name" 2 "$@"; then
    grep -q -- "$needle" "$W/err" && ok "$name: names $needle" ||
      bad "$name: message lacks '$needle': $(cat "$W/err")"
  fi
}
usage "no output" "--output" "$W/robot.urdf"
usage "bad size" "--size" "$W/robot.urdf" --output "$W/x.png" --size 8x8
usage "bad eye" "--eye" "$W/robot.urdf" --output "$W/x.png" --eye 1,2
usage "eye without fixed" "--eye" "$W/robot.urdf" --output "$W/x.png" --camera frame --eye 1,2,3
usage "fixed without eye" "--eye" "$W/robot.urdf" --output "$W/x.png" --camera fixed
usage "slope over 100 %" "option --slope must be within -100..100 %" "$W/robot.urdf" --output "$W/x.png" --slope 150
usage "unknown link" "--follow" "$W/robot.urdf" --output "$W/x.png" --follow nosuch
usage "output is a directory" "--output" "$W/robot.urdf" --output "$W"
# The still is PNG data: another extension is refused, nothing written.
usage "output not .png" "give a name ending in .png" "$W/robot.urdf" --output "$W/still.jpg"
[[ ! -e $W/still.jpg ]] && ok "no still.jpg written" || bad "still.jpg written"
usage "no such directory" "--output" "$W/robot.urdf" --output "$W/nodir/x.png"
usage "fps without frames" "--fps" "$W/robot.urdf" --output "$W/x.png" --fps 10
usage "missing file" "nosuch.urdf" "$W/nosuch.urdf" --output "$W/x.png"
[ ! -e "$W/x.png" ] && ok "no output after bad usage" || bad "x.png left behind"
ls "$W" | grep -q '\.tmp' && bad "temporary files left: $(ls "$W")" || ok "no temporary files"

# A turntable: 0.2 s at 10 frames/s is 2 frames.
if expect "frames" 0 "$W/robot.urdf" --frames "$W/frames" --duration 0.2 \
    --fps 10 --size 160x90; then
  n=$(ls "$W/frames" | wc -l)
  [ "$n" -eq 2 ] && is_png "$W/frames/frame_000000.png" &&
    is_png "$W/frames/frame_000001.png" && ok "2 frames" ||
    bad "expected frame_000000.png, frame_000001.png: $(ls "$W/frames")"
  cmp -s "$W/frames/frame_000000.png" "$W/frames/frame_000001.png" &&
    bad "the camera did not move between frames" || ok "the camera orbits"
fi
# --video when ffmpeg is not installed (none on this PATH).
if PATH=/nonexistent expect "video without ffmpeg" 2 "$W/robot.urdf" \
    --video "$W/v.mp4" --duration 0.1 --size 160x90; then
  grep -q "ffmpeg is not installed" "$W/err" && grep -q -- "--video" "$W/err" &&
    ok "video without ffmpeg: clear message" ||
    bad "video without ffmpeg: $(cat "$W/err")"
  [ ! -e "$W/v.mp4" ] && ok "no video file" || bad "v.mp4 left behind"
fi

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
