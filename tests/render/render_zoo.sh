#!/usr/bin/env bash
# Issue 4, acceptance 4: every file in shared/urdf-zoo/ that its README says
# should load renders a still with `sidcar render` (meshes are absent there:
# each is skipped with a warning), with DISPLAY unset; the files it says a
# loader must reject exit 2 with a message. The two `bad_` geometry files
# may load (the bad visual dropped, with a warning) or be rejected; never a
# crash. A zoo file not classified below fails the test.
#
# usage: render_zoo.sh SIDCAR_EXE ZOO_DIR WORK_DIR
set -u
if [ $# -ne 3 ]; then
  echo "usage: $0 SIDCAR_EXE ZOO_DIR WORK_DIR" >&2
  exit 2
fi
EXE=$1
ZOO=$2
WORK=$3
unset DISPLAY
rm -rf -- "$WORK"
mkdir -p "$WORK" || exit 2

# From the zoo's README ("Expected outcome" and the urdfdom test table).
load=(
  osrf__car_demo/prius_description__urdf__prius.urdf
  bulletphysics__bullet3/data__racecar__racecar.urdf
  bulletphysics__bullet3/data__r2d2.urdf
  ROBOTIS-GIT__turtlebot3/turtlebot3_description__urdf__turtlebot3_burger.urdf
  ROBOTIS-GIT__turtlebot3/turtlebot3_description__urdf__turtlebot3_waffle_pi.urdf
  ros__urdf_tutorial/urdf__07-physics.urdf
  ros__urdf_tutorial/urdf__simple_ddbot.urdf
  ros__urdfdom/urdf_parser__test__basic.urdf
  ros__urdfdom/urdf_parser__test__assets__full_robot_v1_0.urdf
  ros__urdfdom/urdf_parser__test__assets__branching_robot.urdf
)
load_or_reject=(
  ros__urdfdom/urdf_parser__test__assets__bad_mesh_no_filename.urdf
  ros__urdfdom/urdf_parser__test__assets__bad_unknown_geometry_type.urdf
)
reject=(
  bulletphysics__bullet3/data__husky__husky.urdf
  bulletphysics__bullet3/data__racecar__racecar_differential.urdf
  ros__urdfdom/urdf_parser__test__assets__bad_invalid_xml.urdf
  ros__urdfdom/urdf_parser__test__assets__bad_joint_unknown_parent.urdf
  ros__urdfdom/urdf_parser__test__assets__bad_revolute_no_limits.urdf
  ros__urdfdom/urdf_parser__test__assets__bad_two_root_links.urdf
  ros__urdfdom/urdf_parser__test__assets__bad_unknown_joint_type.urdf
  ros__urdfdom/urdf_parser__test__assets__bad_version_too_high.urdf
)

passed=0
failed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
bad() { echo "FAIL $*"; failed=$((failed + 1)); }

is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; }

# run FILE: renders a small still into $WORK; sets rc, png, err.
run() {
  local name
  name=$(basename "$1" .urdf)
  png="$WORK/$name.png"
  err="$WORK/$name.err"
  "$EXE" render "$ZOO/$1" --output "$png" --size 320x180 2>"$err" >/dev/null
  rc=$?
}

for f in "${load[@]}"; do
  run "$f"
  if [ $rc -eq 0 ] && [ -s "$png" ] && is_png "$png"; then
    if grep -q '<mesh' "$ZOO/$f" && ! grep -q 'warning' "$err"; then
      bad "$f: meshes are absent but no warning: $(head -c 300 "$err")"
    else
      ok "$f renders ($(grep -c warning "$err") warnings)"
    fi
  else
    bad "$f: exit $rc: $(head -c 300 "$err")"
  fi
done
for f in "${load_or_reject[@]}"; do
  run "$f"
  if [ $rc -eq 0 ] && is_png "$png" && grep -q 'warning' "$err"; then
    ok "$f renders, the bad visual dropped with a warning"
  elif [ $rc -eq 2 ] && grep -q "$(basename "$f")" "$err"; then
    ok "$f is rejected: $(head -c 120 "$err")"
  else
    bad "$f: exit $rc: $(head -c 300 "$err")"
  fi
done
for f in "${reject[@]}"; do
  run "$f"
  if [ $rc -eq 2 ] && grep -q "$(basename "$f")" "$err" && [ ! -e "$png" ]; then
    ok "$f is rejected (exit 2, named, no PNG)"
  else
    bad "$f: exit $rc, expected 2 naming the file: $(head -c 300 "$err")"
  fi
done
# Every zoo file is classified.
while IFS= read -r path; do
  rel=${path#"$ZOO"/}
  case " ${load[*]} ${load_or_reject[*]} ${reject[*]} " in
    *" $rel "*) ;;
    *) bad "$rel is in the zoo but not classified in $0" ;;
  esac
done < <(find "$ZOO" -name '*.urdf' | sort)

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
