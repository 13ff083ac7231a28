#!/usr/bin/env bash
# The shared urdf-zoo (real-world files, see its README.md): each file
# meets its expected outcome. load: exit 0 (warnings allowed, and the
# listed warning fragment present); reject: exit 2, the message names the
# file and contains the fragment. A zoo file missing from the table fails,
# so that new files get an expectation.
#
# usage: zoo.sh SIDCAR_EXE ZOO_DIR   (exit 77: no zoo here, skipped)
set -u
if [ $# -ne 2 ]; then
  echo "usage: $0 SIDCAR_EXE ZOO_DIR" >&2
  exit 2
fi
EXE=$1
ZOO=$2
if [ ! -d "$ZOO" ]; then
  echo "skip: no urdf-zoo at $ZOO"
  exit 77
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/sidcar-zoo-XXXXXX") || exit 2
trap 'rm -rf -- "$TMP"' EXIT
passed=0
failed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
bad() { echo "FAIL $*"; failed=$((failed + 1)); }

# file | outcome | fragment (stderr; for load: a warning that must appear)
read -r -d '' TABLE <<'TAB'
ROBOTIS-GIT__turtlebot3/turtlebot3_description__urdf__turtlebot3_burger.urdf|load|burger_base.stl' not found
ROBOTIS-GIT__turtlebot3/turtlebot3_description__urdf__turtlebot3_waffle_pi.urdf|load|waffle_pi_base.stl' not found
bulletphysics__bullet3/data__husky__husky.urdf|reject|:97: <origin> 'rpy': unexpanded xacro expression '$(optenv
bulletphysics__bullet3/data__r2d2.urdf|load|mesh 'l_finger.stl' not found
bulletphysics__bullet3/data__racecar__racecar.urdf|load|mesh 'meshes/chassis.STL' not found
bulletphysics__bullet3/data__racecar__racecar_differential.urdf|reject|material 'white' is defined twice
osrf__car_demo/prius_description__urdf__prius.urdf|load|Hybrid.obj' not found
ros__urdf_tutorial/urdf__07-physics.urdf|load|l_finger.dae' not found
ros__urdf_tutorial/urdf__simple_ddbot.urdf|load|has no mass
ros__urdfdom/urdf_parser__test__basic.urdf|load|
ros__urdfdom/urdf_parser__test__assets__full_robot_v1_0.urdf|load|planar joint
ros__urdfdom/urdf_parser__test__assets__branching_robot.urdf|load|
ros__urdfdom/urdf_parser__test__assets__bad_mesh_no_filename.urdf|load|:5: link 'base': <visual>: <mesh>: missing attribute 'filename'; urdfdom drops this visual
ros__urdfdom/urdf_parser__test__assets__bad_unknown_geometry_type.urdf|load|:5: link 'base': <visual>: unknown geometry <torus>
ros__urdfdom/urdf_parser__test__assets__bad_invalid_xml.urdf|reject|:1: malformed XML
ros__urdfdom/urdf_parser__test__assets__bad_joint_unknown_parent.urdf|reject|:6: joint 'j1': unknown parent link 'nonexistent'
ros__urdfdom/urdf_parser__test__assets__bad_revolute_no_limits.urdf|reject|:6: joint 'j1': a revolute joint needs <limit
ros__urdfdom/urdf_parser__test__assets__bad_two_root_links.urdf|reject|:5: links 'root1' (line 4) and 'root2' both have no parent joint
ros__urdfdom/urdf_parser__test__assets__bad_unknown_joint_type.urdf|reject|:6: joint 'j1': unknown type 'spring'
ros__urdfdom/urdf_parser__test__assets__bad_version_too_high.urdf|reject|:3: <robot> 'version': '2.0' is not supported
TAB

listed=" "
while IFS='|' read -r file outcome frag; do
  [ -n "$file" ] || continue
  listed="$listed$file "
  path="$ZOO/$file"
  if [ ! -f "$path" ]; then
    bad "$file: not in the zoo"
    continue
  fi
  # no package path: package:// meshes are absent, as the README says
  ROS_PACKAGE_PATH= timeout 20 "$EXE" check "$path" \
    >"$TMP/out" 2>"$TMP/err"
  rc=$?
  why=()
  if [ "$outcome" = load ]; then
    [ $rc -eq 0 ] || why+=("exit $rc, expected 0")
    grep -q '^robot ' "$TMP/out" || why+=("no summary")
    grep -v '^warning: ' "$TMP/err" | grep -q . &&
      why+=("stderr has lines that are not warnings")
    grep -v '^$' "$TMP/err" | grep -vqF "warning: $path:" &&
      why+=("a warning does not name $path:LINE")
  else
    [ $rc -eq 2 ] || why+=("exit $rc, expected 2")
    grep -qF -- "$path:" "$TMP/err" || why+=("message does not name the file")
    [ -s "$TMP/out" ] && why+=("wrote to stdout")
  fi
  [ -n "$frag" ] && ! grep -qF -- "$frag" "$TMP/err" &&
    why+=("stderr lacks '$frag'")
  if [ ${#why[@]} -eq 0 ]; then
    ok "$file: $outcome ($(grep -c . "$TMP/err") lines on stderr)"
  else
    IFS=';'; bad "$file: ${why[*]}; stderr: $(head -c 400 "$TMP/err")"
    unset IFS
  fi
done <<<"$TABLE"

while IFS= read -r f; do
  rel=${f#"$ZOO"/}
  case "$listed" in
  *" $rel "*) ;;
  *) bad "$rel: in the zoo but not in this test's table" ;;
  esac
done < <(find "$ZOO" -name '*.urdf' | sort)

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
