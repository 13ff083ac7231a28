#!/usr/bin/env bash
# Every file in tests/urdf/good: `sidcar check` exits 0, prints the summary
# (robot, links, bodies, joints, dof, masses) and no warning, given the
# package path of good/packages; and check --help documents --package-path.
#
# usage: good_files.sh SIDCAR_EXE GOOD_DIR
set -u
if [ $# -ne 2 ]; then
  echo "usage: $0 SIDCAR_EXE GOOD_DIR" >&2
  exit 2
fi
EXE=$1
DIR=$2
TMP=$(mktemp -d "${TMPDIR:-/tmp}/sidcar-good-XXXXXX") || exit 2
trap 'rm -rf -- "$TMP"' EXIT
passed=0
failed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
bad() { echo "FAIL $*"; failed=$((failed + 1)); }

for f in "$DIR"/*.urdf; do
  name=$(basename "$f")
  "$EXE" check "$f" --package-path "$DIR/packages" >"$TMP/out" 2>"$TMP/err"
  rc=$?
  why=()
  [ $rc -eq 0 ] || why+=("exit $rc")
  [ -s "$TMP/err" ] && why+=("stderr: $(head -c 300 "$TMP/err")")
  for key in robot links bodies joints dof 'sid elements' loops gears \
             drives 'body masses \[kg\]' 'total mass \[kg\]'; do
    grep -qE "^$key" "$TMP/out" || why+=("no '$key' line")
  done
  if [ ${#why[@]} -eq 0 ]; then ok "$name"; else
    IFS=';'; bad "$name: ${why[*]}"; unset IFS
  fi
done

# known figures of the two models
"$EXE" check "$DIR/merge.urdf" --package-path "$DIR/packages" >"$TMP/m" 2>&1
grep -qE '^dof +7 ' "$TMP/m" && grep -qE '^bodies +2 ' "$TMP/m" &&
  grep -qE '^total mass \[kg\] 3\.75$' "$TMP/m" &&
  grep -qE '^  base +3$' "$TMP/m" && ok "merge.urdf: dof, bodies, masses" ||
  bad "merge.urdf summary: $(cat "$TMP/m")"
"$EXE" check "$DIR/engine_rig.urdf" >"$TMP/e" 2>&1
grep -qE '^dof +3 ' "$TMP/e" &&
  grep -qE '^sid elements +2 on joints, 3 bushings' "$TMP/e" &&
  grep -qE '^loops +2$' "$TMP/e" && grep -qE '^gears +1$' "$TMP/e" &&
  grep -qE '^drives +1$' "$TMP/e" &&
  grep -qE '^joints +7: fixed 1, continuous 3, prismatic 2, floating 1$' \
    "$TMP/e" && ok "engine_rig.urdf: dof, elements, joints by type" ||
  bad "engine_rig.urdf summary: $(cat "$TMP/e")"

# without the package path the collision mesh is missing: exit 0, a warning
"$EXE" check "$DIR/merge.urdf" --package-path /nonexistent >"$TMP/o" \
  2>"$TMP/w"
rc=$?
[ $rc -eq 0 ] && grep -q '^warning: .*merge.urdf:[0-9]*: .*bracket.stl.*blocks a run' "$TMP/w" &&
  ok "missing collision mesh: exit 0, a blocking warning" ||
  bad "missing collision mesh: exit $rc; $(cat "$TMP/w")"
# a stop engaged at x = 0 (a top-out holding a spring's preload) under the
# default secant damping stiffness: exit 0, a warning at the element's line
# that names the way out; with stiffness="tangent" none
topout() {
  cat <<EOF2
<?xml version="1.0"?>
<robot name="topout" xmlns:sidcar="https://sidcar.dev/urdf">
  <link name="world"/>
  <link name="mass"><inertial><mass value="10"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="slide" type="prismatic"><parent link="world"/><child link="mass"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <sidcar:sid joint="slide" k="1e4" loss="0.1" omega1="2"$1>
    <stop side="rebound" gap="-0.01" coef="1e7" exp="2"/>
  </sidcar:sid>
</robot>
EOF2
}
topout "" >"$TMP/topout.urdf"
"$EXE" check "$TMP/topout.urdf" >"$TMP/t" 2>"$TMP/tw"
rc=$?
[ $rc -eq 0 ] && grep -q "^warning: .*topout.urdf:6: .*the backbone is -1000 at x = 0.*stiffness=\"tangent\"" "$TMP/tw" &&
  ok "secant SID on a stop engaged at x = 0: exit 0, a warning at its line" ||
  bad "secant SID on a stop engaged at x = 0: exit $rc; $(cat "$TMP/tw")"
topout ' stiffness="tangent"' >"$TMP/topout.urdf"
"$EXE" check "$TMP/topout.urdf" >"$TMP/t" 2>"$TMP/tw"
rc=$?
[ $rc -eq 0 ] && [ ! -s "$TMP/tw" ] && ok "the same with stiffness=tangent: no warning" ||
  bad "stiffness=tangent: exit $rc; $(cat "$TMP/tw")"
# ROS_PACKAGE_PATH stands in for --package-path
ROS_PACKAGE_PATH="/nonexistent:$DIR/packages" "$EXE" check "$DIR/merge.urdf" \
  >/dev/null 2>"$TMP/w"
[ ! -s "$TMP/w" ] && ok "ROS_PACKAGE_PATH finds package:// meshes" ||
  bad "ROS_PACKAGE_PATH: $(cat "$TMP/w")"

# usage
"$EXE" check --help >"$TMP/h" 2>&1 && grep -q -- '--package-path' "$TMP/h" &&
  grep -q 'default: ' "$TMP/h" && ok "check --help" || bad "check --help"
"$EXE" check >/dev/null 2>"$TMP/u"; rc=$?
[ $rc -eq 2 ] && [ -s "$TMP/u" ] && ok "check without a file: exit 2" ||
  bad "check without a file: exit $rc"
"$EXE" check "$DIR/merge.urdf" "$DIR/merge.urdf" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && ok "check with two files: exit 2" || bad "two files: $rc"
"$EXE" check "$DIR/no_such.urdf" >/dev/null 2>"$TMP/u"; rc=$?
[ $rc -eq 2 ] && grep -q 'no_such.urdf: cannot open' "$TMP/u" &&
  ok "missing file: exit 2" || bad "missing file: exit $rc; $(cat "$TMP/u")"
"$EXE" check "$DIR" >/dev/null 2>"$TMP/u"; rc=$?
[ $rc -eq 2 ] && ok "a directory: exit 2" || bad "a directory: exit $rc"

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
