#!/usr/bin/env bash
# sidcar render on a real ROS robot with Collada meshes (the Kobuki of
# shared/urdf-dae): the still, byte-identical twice, no warning;
# --collision draws the collision cylinders instead (another image, also
# byte-identical twice); a still where nothing could be drawn is a warning
# naming why (exit 0): the meshes not found (no --package-path), or
# --collision on a model without collision shapes; bad mesh files and
# textures are warnings naming them.
#
# usage: render_dae_cli.sh SIDCAR_EXE KOBUKI_PACKAGE_DIR WORK_DIR
set -u
if [ $# -ne 3 ]; then
  echo "usage: $0 SIDCAR_EXE KOBUKI_PACKAGE_DIR WORK_DIR" >&2
  exit 2
fi
EXE=$1
PKG=$2
W=$3
URDF=$PKG/micro-ros_kobuki_demo_robot-description/urdf/kobuki.urdf
unset DISPLAY
rm -rf -- "$W"
mkdir -p "$W" || exit 2
passed=0
failed=0
ok() { echo "ok   $1"; passed=$((passed + 1)); }
bad() { echo "FAIL $1"; failed=$((failed + 1)); }

# run NAME ARGS...: sidcar render ARGS must exit 0; stderr in $W/err.
run() {
  local name=$1
  shift
  "$EXE" render "$@" >"$W/out" 2>"$W/err"
  local rc=$?
  [ $rc -eq 0 ] && ok "$name: exit 0" && return 0
  bad "$name: exit $rc: $(head -c 300 "$W/err")"
  return 1
}
K=(--size 320x180 --package-path "$PKG")

for n in 1 2; do
  run "visuals $n" "$URDF" "${K[@]}" --output "$W/visual$n.png"
  grep -q "warning" "$W/err" && bad "visuals: warnings: $(cat "$W/err")" ||
    ok "visuals $n: no warning"
  run "collision $n" "$URDF" "${K[@]}" --collision --output "$W/collision$n.png"
  grep -q "warning" "$W/err" && bad "collision: warnings: $(cat "$W/err")" ||
    ok "collision $n: no warning"
done
cmp -s "$W/visual1.png" "$W/visual2.png" && ok "visuals: byte-identical" ||
  bad "the two visual stills differ"
cmp -s "$W/collision1.png" "$W/collision2.png" &&
  ok "collision: byte-identical" || bad "the two collision stills differ"
cmp -s "$W/visual1.png" "$W/collision1.png" &&
  bad "--collision drew the same image as the visuals" ||
  ok "--collision draws another image"

# Meshes not found: each one a warning, and the still a warning saying
# that nothing could be drawn, and why.
run "no package path" "$URDF" --size 320x180 --package-path "$W" \
  --output "$W/none.png"
grep -q "nothing drawn: none of the model's 4 visuals could be drawn" "$W/err" &&
  ok "nothing drawn: named" || bad "no 'nothing drawn' warning: $(cat "$W/err")"
[ "$(grep -c "main_body.dae" "$W/err")" -ge 1 ] && ok "the missing mesh named" ||
  bad "the missing meshes are not named: $(cat "$W/err")"

# A model with visuals but no collision shapes.
cat > "$W/nocol.urdf" <<'URDF'
<?xml version="1.0"?>
<robot name="no_collision">
  <link name="base"><visual><geometry><box size="1 1 1"/></geometry></visual></link>
</robot>
URDF
run "--collision, none" "$W/nocol.urdf" --size 160x90 --collision \
  --output "$W/nocol.png"
grep -q "nothing drawn: the model has no collision shapes" "$W/err" &&
  ok "no collision shapes: named" || bad "no warning: $(cat "$W/err")"

# Bad mesh files: each a warning naming the file and what assimp says,
# never a crash (the sanitizer round runs this too); the box beside them
# is drawn. A texture that is not an image: a warning, the mesh drawn.
B=$W/bad
mkdir -p "$B"
: >"$B/empty.stl"
printf 'solid x\n' >"$B/ascii.stl"
head -c 80 /dev/zero >"$B/count.stl"
printf '\377\377\377\177' >>"$B/count.stl" # 2^31 triangles in 84 bytes
printf '<COLLADA><library_geometries><geometry' >"$B/cut.dae"
printf 'v 0 0 0\nv 1 0 0\nf 1 2 9\n' >"$B/index.obj"
printf '{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":5}}]}]}' >"$B/accessor.gltf"
cp "$PKG/micro-ros_kobuki_demo_robot-description/meshes/olimex_board.dae" "$B/board.dae"
echo "not a JPEG" >"$B/olimex_board.jpg"
{
  echo '<?xml version="1.0"?><robot name="bad_meshes"><link name="base">'
  for f in empty.stl ascii.stl count.stl cut.dae index.obj accessor.gltf board.dae; do
    echo "<visual><geometry><mesh filename=\"$f\"/></geometry></visual>"
  done
  echo '<visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>'
  echo '</link></robot>'
} >"$B/bad.urdf"
run "bad meshes" "$B/bad.urdf" --size 160x90 --output "$B/bad.png"
for f in empty.stl ascii.stl count.stl cut.dae index.obj accessor.gltf; do
  grep -q "$f: not read: .*; visual skipped" "$W/err" && ok "$f: warning" ||
    bad "$f: no warning: $(cat "$W/err")"
done
grep -q "texture 'olimex_board.jpg' not read" "$W/err" &&
  ok "unreadable texture: warning" || bad "texture: $(cat "$W/err")"
grep -q "nothing drawn" "$W/err" && bad "the box was not drawn" ||
  ok "the rest is drawn"

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
