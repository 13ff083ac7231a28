#!/usr/bin/env bash
# Faults and bad input (issue 15): every case asserts the exit status, a
# fragment of the message, and what is on disk afterwards.
#
# usage: faults.sh SIDCAR_EXE SOURCE_DIR WORKDIR
set -u

if [ $# -ne 3 ]; then
  echo "usage: $0 SIDCAR_EXE SOURCE_DIR WORKDIR" >&2
  exit 2
fi
EXE=$1
SRC=$2
WORK=$3
if [ ! -x "$EXE" ]; then
  echo "$0: '$EXE' is not an executable" >&2
  exit 2
fi
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sc_work_dir "$WORK"

n=0

# expect NAME RC FRAGMENT... :: ARGS...
# Runs `sidcar ARGS...` (with a 120 s limit) and expects exit status RC and
# every FRAGMENT in stderr. The stderr is left in $LAST_ERR.
expect() {
  local name=$1 want=$2
  shift 2
  local frags=()
  while [ $# -gt 0 ] && [ "$1" != "::" ]; do
    frags+=("$1")
    shift
  done
  shift # the ::
  LAST_ERR="$WORK/stderr_$n.txt"
  timeout 120 "$EXE" "$@" >"$WORK/stdout_$n.txt" 2>"$LAST_ERR"
  local rc=$? why=()
  [ $rc -eq "$want" ] || why+=("exit status $rc, expected $want")
  local f
  for f in "${frags[@]}"; do
    grep -qF -- "$f" "$LAST_ERR" || why+=("stderr lacks '$f'")
  done
  if [ ${#why[@]} -eq 0 ]; then
    ok "$name: $(head -c 200 "$LAST_ERR" | head -n 1)"
    n=$((n + 1))
    return 0
  fi
  local IFS=';'
  bad "$name: ${why[*]}; stderr: $(head -c 400 "$LAST_ERR" | tr '\n' ' ')"
  n=$((n + 1))
  return 1
}

# is_type NAME PATH TEST: `test TEST PATH` holds afterwards.
is_type() {
  if [ "$3" "$2" ]; then ok "$1: $2 still there ($3)"
  else bad "$1: $2 is gone or changed type"; fi
}

no_tmp() {
  local left
  left=$(find "$WORK" -name '*.tmp*' -print)
  if [ -z "$left" ]; then ok "$1: no temporary files"
  else bad "$1: temporary files left: $(echo $left)"; rm -f -- $left; fi
}

RIG=(rig --freq 2 --amp 0.01 --duration 1 --rate 200 --k 1000 --loss 0.2
     --omega1 1)
MOUNT="$SRC/vehicles/mount_rig.urdf"

# --- 1. an output that is an existing special file -------------------------
SP="$WORK/special"
mkdir -p "$SP"
mkfifo "$SP/fifo"
expect "rig --output FIFO" 2 "option --output" "is a FIFO" :: \
  "${RIG[@]}" --output "$SP/fifo"
is_type "rig --output FIFO" "$SP/fifo" -p
expect "rig --plot FIFO" 2 "option --plot" "is a FIFO" :: \
  "${RIG[@]}" --output "$SP/plot.csv" --plot "$SP/fifo"
is_type "rig --plot FIFO" "$SP/fifo" -p
[ -e "$SP/plot.csv" ] && bad "rig --plot FIFO: left $SP/plot.csv"
mkdir -p "$SP/run"
mkfifo "$SP/run/channels.csv"
expect "run: channels.csv a FIFO" 2 "option --output" "channels.csv" \
  "is a FIFO" :: run "$MOUNT" --duration 0.01 --no-settle --output "$SP/run"
is_type "run: channels.csv a FIFO" "$SP/run/channels.csv" -p
[ -e "$SP/run/summary.json" ] && bad "run: channels.csv a FIFO: left summary"
ln -s "$SP/fifo" "$SP/link_fifo"
expect "rig --output link to a FIFO" 2 "symbolic link to a FIFO" :: \
  "${RIG[@]}" --output "$SP/link_fifo"
is_type "rig --output link to a FIFO" "$SP/link_fifo" -L
is_type "rig --output link to a FIFO" "$SP/fifo" -p
ln -s "$SP/nothing" "$SP/dangling"
expect "rig --output dangling link" 2 "symbolic link to nothing" :: \
  "${RIG[@]}" --output "$SP/dangling"
is_type "rig --output dangling link" "$SP/dangling" -L
# A link to a regular file: the file is replaced, the link stays.
echo old >"$SP/regular.csv"
ln -s regular.csv "$SP/link_regular"
expect "rig --output link to a regular file" 0 :: \
  "${RIG[@]}" --output "$SP/link_regular"
is_type "rig --output link to a regular file" "$SP/link_regular" -L
if head -n 1 "$SP/regular.csv" | grep -q '^t'; then
  ok "rig --output link to a regular file: the file it names is written"
else
  bad "rig --output link to a regular file: $SP/regular.csv not written"
fi
if mknod "$SP/null" c 1 3 2>/dev/null; then
  expect "rig --output char device" 2 "option --output" \
    "is a character device" :: "${RIG[@]}" --output "$SP/null"
  is_type "rig --output char device" "$SP/null" -c
  mknod "$SP/run/summary.json" c 1 3
  rm -f "$SP/run/channels.csv"
  expect "run: summary.json a device" 2 "option --output" "summary.json" \
    "is a character device" :: run "$MOUNT" --duration 0.01 --no-settle \
    --output "$SP/run"
  is_type "run: summary.json a device" "$SP/run/summary.json" -c
  [ -e "$SP/run/channels.csv" ] && bad "run: summary.json a device: left csv"
  if "$EXE" render --help >/dev/null 2>&1; then
    expect "render --output char device" 2 "option --output" \
      "is a character device" :: render "$MOUNT" --output "$SP/null"
    is_type "render --output char device" "$SP/null" -c
  fi
else
  echo "skip character device cases: mknod is refused here"
fi
no_tmp "special files"


# --- 2. extreme inputs: no ODE abort (134); exit 2 at build or exit 1 -----
X="$WORK/extreme"
mkdir -p "$X"
sed 's/k="1.5e5"/k="2e12"/' "$MOUNT" >"$X/stiff.urdf"
expect "bushing k = 2e12" 2 "stiff.urdf:134: bushing 'mount_torque_rod'" \
  "channel x" "k dt^2 / m" :: run "$X/stiff.urdf" --duration 0.01 \
  --output "$X/o_stiff"
[ -e "$X/o_stiff/channels.csv" ] && bad "bushing k = 2e12: left channels.csv"
expect "run --dt 0.1" 2 "mount_rig.urdf:110: bushing 'mount_engine'" \
  "take dt <" :: run "$MOUNT" --dt 0.1 --duration 1 --output "$X/o_dt"
sed 's|<origin xyz="-0.36 0 0.27"/>|<origin xyz="-0.36 0 1e200"/>|' "$MOUNT" \
  >"$X/far.urdf"
expect "bushing origin z = 1e200" 1 "the settle diverged" "body 'block'" \
  "mount_torque_rod" :: run "$X/far.urdf" --duration 0.01 --output "$X/o_far"
expect "--torque-mean 1e10" 1 "diverged" "body 'block'" "would change" :: \
  run "$MOUNT" --torque-link block --torque-mean 1e10 --duration 0.1 \
  --output "$X/o_tm"
printf 'duration: 0.5\ninputs:\n  torque.block.y:\n    points: [[0.0, 0.0], [0.2, 1e308]]\n' \
  >"$X/ramp.yaml"
if expect "scenario torque ramp to 1e308" 1 "t = 0.2" "body 'block'" \
  "diverged" "rows up to then kept" :: run "$MOUNT" --scenario "$X/ramp.yaml" \
  --output "$X/o_ramp"; then
  rows=$(($(wc -l <"$X/o_ramp/channels.csv") - 1))
  if [ "$rows" -ge 100 ] && grep -q '"status": "diverged"' \
     "$X/o_ramp/summary.json"; then
    ok "scenario torque ramp to 1e308: $rows rows kept, status diverged"
  else
    bad "scenario torque ramp to 1e308: $rows rows, summary: $(head -c 200 "$X/o_ramp/summary.json")"
  fi
fi
sed 's/k="1e4"/k="1e12"/' "$SRC/tests/sim/sid_offset.urdf" >"$X/stiff_sid.urdf"
expect "axis SID k = 1e12" 2 "stiff_sid.urdf:15: sidcar:sid 'column'" \
  "k dt^2 / m" "take dt <" :: run "$X/stiff_sid.urdf" --duration 0.01 \
  --output "$X/o_sid"
# What ODE divides by or multiplies into gravity, and positions it cannot
# resolve (found by run_fuzz.sh: ODE asserted in dxNormalize4 or in its
# transmission): refused before ODE sees them, exit 2 naming file:line.
sed '44s/value="40"/value="1e-310"/' "$MOUNT" >"$X/denormal.urdf"
expect "mass 1e-310 (subnormal)" 2 "denormal.urdf:41: link 'frame'" \
  "has a mass of 1e-310 kg; a run needs 1e-20 to 1e+20 kg" :: \
  run "$X/denormal.urdf" --duration 0.01 --no-settle --output "$X/o_m"
sed '81s/value="150"/value="1e308"/' "$MOUNT" >"$X/heavy.urdf"
expect "mass 1e308" 2 "heavy.urdf:78: link 'block'" "mass of 1e+308 kg" :: \
  run "$X/heavy.urdf" --duration 0.01 --output "$X/o_m"
sed '82s/ixx="6.5" ixy="0" ixz="0.4" iyy="4.5" iyz="0" izz="5.5"/ixx="4e-320" ixy="0" ixz="0" iyy="4e-320" iyz="0" izz="4e-320"/' \
  "$MOUNT" >"$X/tiny_i.urdf"
expect "inertia 4e-320" 2 "tiny_i.urdf:78: link 'block'" \
  "principal moments of inertia" "a run needs 1e-30 to 1e+30" :: \
  run "$X/tiny_i.urdf" --duration 0.01 --output "$X/o_m"
sed '72s|<origin xyz="0 0 0"/>|<origin xyz="0 0 1e45"/>|' "$MOUNT" >"$X/far_joint.urdf"
expect "joint origin z = 1e45" 2 "far_joint.urdf:41: link 'frame' (its frame" \
  "is 1e+45 m from the origin" "within 1e+06 m" :: \
  run "$X/far_joint.urdf" --duration 0.01 --output "$X/o_m"
expect "joint origin z = 1e45 (check)" 0 "[blocks a run]" :: \
  check "$X/far_joint.urdf"
sed 's/ratio="-0.289435600578871"/ratio="-3e122"/' "$SRC/vehicles/driveline.urdf" \
  >"$X/gear.urdf"
expect "gear ratio 3e122" 2 "gear.urdf:232: sidcar:gear 'first_gear'" \
  "'ratio' must be within 1e-4 .. 1e4 in magnitude" :: \
  run "$X/gear.urdf" --duration 0.01 --output "$X/o_m"
[ -e "$X/o_m" ] && bad "refused models: left $X/o_m"
no_tmp "extreme inputs"

# --- 4. and 5. YAML: depth, documents, duplicate keys, aliases ------------
Y="$WORK/yaml"
mkdir -p "$Y"
head -c 200000 /dev/zero | tr '\0' '[' >"$Y/deep.yaml"
expect "YAML 200k deep" 2 "deep.yaml:1: YAML nested deeper than 16" :: \
  run "$MOUNT" --scenario "$Y/deep.yaml" --output "$Y/o"
printf 'duration: 1\ninputs:\n  torque.block.y: [[0, 0], [1, {a: {b: [[[[[[[[[[[[[[1]]]]]]]]]]]]]]}}]]\n' \
  >"$Y/deep17.yaml"
expect "YAML 17 deep" 2 "deep17.yaml:3: YAML nested deeper than 16" :: \
  run "$MOUNT" --scenario "$Y/deep17.yaml" --output "$Y/o"
printf 'duration: 0.01\ndt: 1e-4\n\nduration: 2\n' >"$Y/dup_root.yaml"
expect "YAML duplicate key" 2 "dup_root.yaml:4: key 'duration' is given" \
  "first at line 1" :: run "$MOUNT" --scenario "$Y/dup_root.yaml" \
  --output "$Y/o"
printf 'duration: 0.01\ninputs:\n  torque.block.y:\n    points: [[0, 0], [1, 1]]\n    points: [[0, 0], [1, 2]]\n' \
  >"$Y/dup_input.yaml"
expect "YAML duplicate key in an input" 2 "dup_input.yaml:5: key 'points'" \
  :: run "$MOUNT" --scenario "$Y/dup_input.yaml" --output "$Y/o"
printf 'duration: 0.01\n---\nduration: 2\n' >"$Y/two_docs.yaml"
expect "YAML second document" 2 "two_docs.yaml:2: a second YAML document" \
  :: run "$MOUNT" --scenario "$Y/two_docs.yaml" --output "$Y/o"
printf -- '---\nduration: 0.01\n...\n---\n' >"$Y/two_docs_end.yaml"
expect "YAML second (empty) document" 2 "two_docs_end.yaml:4: a second" \
  :: run "$MOUNT" --scenario "$Y/two_docs_end.yaml" --output "$Y/o"
printf 'duration: 0.01\nx: &a [1]\ny: *a\n' >"$Y/alias.yaml"
expect "YAML alias" 2 "alias.yaml:3: YAML aliases" :: \
  run "$MOUNT" --scenario "$Y/alias.yaml" --output "$Y/o"
printf -- '---\nduration: 0.01\n' >"$Y/one_doc.yaml"
expect "YAML one document with ---" 0 :: \
  run "$MOUNT" --scenario "$Y/one_doc.yaml" --no-settle --output "$Y/o1"
[ -e "$Y/o/channels.csv" ] && bad "YAML cases: left $Y/o/channels.csv"

# --- 5. URDF: content after the root element ------------------------------
U="$WORK/urdf"
mkdir -p "$U"
nl=$(wc -l <"$MOUNT")
{ cat "$MOUNT"; printf '<robot name="second"/>\n'; } >"$U/two_robots.urdf"
expect "URDF second <robot>" 2 \
  "two_robots.urdf:$((nl + 1)): a second root element <robot>" :: \
  check "$U/two_robots.urdf"
{ cat "$MOUNT"; printf '\n  trailing text\n'; } >"$U/trailing.urdf"
expect "URDF trailing text" 2 \
  "trailing.urdf:$((nl + 2)): text after the root element" :: \
  check "$U/trailing.urdf"
expect "URDF trailing text (run)" 2 "text after the root element" :: \
  run "$U/trailing.urdf" --output "$U/o"
[ -e "$U/o/channels.csv" ] && bad "URDF trailing text (run): left output"
{ cat "$MOUNT"; printf '<!-- a comment -->\n<?pi x?>\n\n'; } >"$U/tail_ok.urdf"
expect "URDF comment after the root" 0 :: check "$U/tail_ok.urdf"
# A comment holding "--" (ROS files have them; not valid XML, which TinyXML
# and urdfdom read): a warning naming file:line, exit 0, the model whole.
{ head -n 1 "$MOUNT"; printf '<!-- run it with\n   --duration 2 -->\n'
  tail -n +2 "$MOUNT"; } >"$U/dashdash.urdf"
expect "URDF comment with '--' (check)" 0 \
  "warning: $U/dashdash.urdf:3: an XML comment contains '--'" :: \
  check "$U/dashdash.urdf"
if [ "$(grep -c . "$LAST_ERR")" -eq 1 ] &&
   grep -q '^warnings *1 (0 block a run)' "$WORK/stdout_$((n - 1)).txt" &&
   grep -q '^total mass \[kg\] 190$' "$WORK/stdout_$((n - 1)).txt"; then
  ok "URDF comment with '--' (check): one warning, the model read whole"
else
  bad "URDF comment with '--' (check): $(cat "$LAST_ERR" "$WORK/stdout_$((n - 1)).txt")"
fi
# Three such comments (one ending "--->"): one warning at the first, the
# others counted; a run goes on (exit 0) with the warning.
{ head -n 1 "$MOUNT"; printf '<!-- plain -->\n<!-- ends badly --->\n'
  tail -n +2 "$MOUNT"; printf '<!-- a -- b -->\n<!-- -- -->\n'; } \
  >"$U/dashdash3.urdf"
expect "URDF comments with '--' (run)" 0 \
  "warning: $U/dashdash3.urdf:3: an XML comment contains '--'" \
  "and 2 more comments after it" :: run "$U/dashdash3.urdf" \
  --duration 0.01 --no-settle --quiet --output "$U/o_dd"
[ -s "$U/o_dd/channels.csv" ] || bad "URDF comments with '--' (run): no channels.csv"
printf '<?xml version="1.0"?>\n<!-- fine - dashes - apart -->\n<!---->\n' \
  >"$U/dash_ok.urdf"
tail -n +2 "$MOUNT" >>"$U/dash_ok.urdf"
expect "URDF comments with single dashes" 0 :: check "$U/dash_ok.urdf"
grep -q warning "$LAST_ERR" && bad "URDF comments with single dashes: $(cat "$LAST_ERR")"

# --- 5b. run --size without --frames (issue 15 item 5): checked anyway ----
Z="$WORK/size"
mkdir -p "$Z"
for v in 0x0 1x0 15x16 16x15 -640x480 640x-480 8193x100 \
         99999999999999999999x100 640x480x 640 x480 abc; do
  expect "run --size '$v' (no frames)" 2 "option --size: '$v' is not" \
    "WIDTHxHEIGHT with 16 to 8192" :: run "$MOUNT" --size "$v" \
    --duration 0.01 --no-settle --quiet --output "$Z/o"
done
expect "run --size '' (no frames)" 2 "option --size: empty value" :: \
  run "$MOUNT" --size '' --duration 0.01 --no-settle --quiet --output "$Z/o"
[ -e "$Z/o" ] && bad "run --size: left the output folder $Z/o"
expect "run --size 16x8192 (no frames)" 0 :: run "$MOUNT" --size 16x8192 \
  --duration 0.01 --no-settle --quiet --output "$Z/ok"
[ -s "$Z/ok/channels.csv" ] || bad "run --size 16x8192: no channels.csv"

# --- 6. rig: non-finite results are a failed run --------------------------
G="$WORK/rig"
mkdir -p "$G"
printf 't,x\n0,0\n0.01,1e298\n0.02,-1e298\n0.03,1e298\n0.04,0\n' >"$G/huge.csv"
expect "rig x near 1e298" 1 "is not finite" "the run failed" :: \
  rig --input "$G/huge.csv" --k 1000 --loss 0.2 --omega1 1 \
  --output "$G/huge_out.csv"
[ -e "$G/huge_out.csv" ] && bad "rig x near 1e298: left the output"
expect "rig x near 1e298 (stdout)" 1 "is not finite" :: \
  rig --input "$G/huge.csv" --k 1000 --loss 0.2 --omega1 1
if grep -qi 'inf' "$WORK/stdout_$((n - 1)).txt"; then
  bad "rig x near 1e298 (stdout): wrote inf rows"
else
  ok "rig x near 1e298 (stdout): no rows written"
fi
no_tmp "rig"

# --- 7. a full disk while recording (issue 13's writer thread) ----------
# The file size limit (RLIMIT_FSIZE, SIGXFSZ ignored) makes a write fail
# with EFBIG as a full disk's fails with ENOSPC: the rows' writer (a thread
# of its own) reports it at the next row, or the finish does, and the run
# stops: exit 1, the file named in one line, nothing left of the run. The
# rig records 1000 rows a simulated second, 2 MB of CSV and 1.4 MB of HDF5,
# far over the 100 KiB allowed; channels.h5 writes its chunks at its
# 1024th row (3 s: the error at a row) or at its close (0.5 s: at the
# finish). (Before the writer thread a failed HDF5 close crashed the
# process at its exit, SIGSEGV: sidcar/hdf5_writer.c, H5dont_atexit.)
D="$WORK/full"
mkdir -p "$D"
for c in "csv 3" "hdf5 3" "hdf5 0.5"; do
  set -- $c
  fmt=$1 dur=$2 name="full disk ($1, $2 s)" out="$D/$1_$2"
  file=channels.$([ "$fmt" = csv ] && echo csv || echo h5)
  # (under the sanitizers: HDF5's own leak after its failed close ignored)
  ( trap '' XFSZ; ulimit -f 100
    export LSAN_OPTIONS="suppressions=$SRC/tests/cli/lsan-hdf5.supp:print_suppressions=0"
    exec timeout 120 "$EXE" run "$MOUNT" --shake-freq 12 --shake-amp 5e-4 \
      --duration "$dur" --quiet --format "$fmt" --output "$out" ) \
    >"$out.out" 2>"$out.err"
  rc=$?
  if [ $rc -eq 1 ] && grep -qF "cannot write" "$out.err" &&
     grep -qF "$out/$file" "$out.err" && [ "$(wc -l <"$out.err")" -eq 1 ]
  then
    ok "$name: exit 1, $(head -c 160 "$out.err")"
  else
    bad "$name: rc $rc, stderr: $(head -c 400 "$out.err")"
  fi
  left=$(ls -A "$out")
  [ -z "$left" ] && ok "$name: nothing left in the folder" ||
    bad "$name: left $left"
done

sc_done
