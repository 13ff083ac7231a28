#!/usr/bin/env bash
# --help of sidcar and of every command: exit 0, every option line carries
# "default:", physical quantities show their unit in brackets; usage errors
# exit 2; --version prints "sidcar VERSION"; "sidcar help CMD" is
# "sidcar CMD --help", byte for byte.
#
# usage: help.sh SIDCAR_EXE VERSION
set -u

if [ $# -ne 2 ]; then
  echo "usage: $0 SIDCAR_EXE VERSION" >&2
  exit 2
fi
EXE=$1
VERSION=$2
if [ ! -x "$EXE" ]; then
  echo "$0: '$EXE' is not an executable" >&2
  exit 2
fi

passed=0
failed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
bad() { echo "FAIL $*"; failed=$((failed + 1)); }

TMP=$(mktemp -d "${TMPDIR:-/tmp}/sidcar-help-XXXXXX") || exit 2
trap 'rm -rf -- "$TMP"' EXIT

# expect_exit NAME CODE ARGS...: runs sidcar ARGS, output in $TMP/out, err.
expect_exit() {
  local name=$1 code=$2
  shift 2
  "$EXE" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  if [ $rc -eq "$code" ]; then
    ok "$name: exit $rc"
    return 0
  fi
  bad "$name: exit $rc, expected $code; stderr: $(head -c 200 "$TMP/err")"
  return 1
}

# --- sidcar -----------------------------------------------------------------
if expect_exit "sidcar --help" 0 --help; then
  if grep -qE '^ +rig( |$)' "$TMP/out"; then
    ok "sidcar --help lists rig"
  else
    bad "sidcar --help does not list rig"
  fi
fi
expect_exit "sidcar -h" 0 -h
expect_exit "sidcar help" 0 help
if expect_exit "sidcar (no arguments)" 2; then
  if [ -s "$TMP/err" ] && [ ! -s "$TMP/out" ]; then
    ok "sidcar (no arguments): usage on stderr only"
  else
    bad "sidcar (no arguments): expected usage on stderr, nothing on stdout"
  fi
fi
if expect_exit "sidcar nosuch" 2 nosuch; then
  if grep -qF "nosuch" "$TMP/err"; then
    ok "sidcar nosuch: message names the command"
  else
    bad "sidcar nosuch: stderr does not name 'nosuch': $(cat "$TMP/err")"
  fi
fi

# --- sidcar --version, sidcar help CMD ----------------------------------------
if expect_exit "sidcar --version" 0 --version; then
  if [ "$(cat "$TMP/out")" = "sidcar $VERSION" ] && [ ! -s "$TMP/err" ]; then
    ok "sidcar --version: $(cat "$TMP/out")"
  else
    bad "sidcar --version: '$(cat "$TMP/out")', expected 'sidcar $VERSION'"
  fi
fi
ncmd=0
for cmd in $(sed -n 's/^  \([a-z]\+\) .*/\1/p' <("$EXE" --help)); do
  ncmd=$((ncmd + 1))
  "$EXE" "$cmd" --help >"$TMP/direct" 2>&1
  rc1=$?
  "$EXE" help "$cmd" >"$TMP/via_help" 2>&1
  rc2=$?
  if [ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && [ -s "$TMP/direct" ] &&
     cmp -s "$TMP/direct" "$TMP/via_help"; then
    ok "sidcar help $cmd = sidcar $cmd --help"
  else
    bad "sidcar help $cmd (exit $rc2) differs from sidcar $cmd --help (exit $rc1)"
  fi
done
[ $ncmd -ge 2 ] || bad "sidcar --help lists $ncmd commands"
if expect_exit "sidcar help nosuch" 2 help nosuch; then
  grep -qF "nosuch" "$TMP/err" && [ ! -s "$TMP/out" ] &&
    ok "sidcar help nosuch: message names the command" ||
    bad "sidcar help nosuch: stderr '$(cat "$TMP/err")'"
fi
expect_exit "sidcar help rig run (two commands)" 2 help rig run

# --- sidcar rig --help ---------------------------------------------------------
expect_exit "sidcar rig -h" 0 rig -h
if expect_exit "sidcar rig --help" 0 rig --help; then
  help="$TMP/rig_help"
  cp "$TMP/out" "$help"
  [ -s "$TMP/err" ] && bad "sidcar rig --help wrote to stderr"

  # every option line has a default (--help itself has none to give), and
  # no metavar says FILE for what is not a file
  lines=0
  missing=()
  while IFS= read -r line; do
    lines=$((lines + 1))
    case "$line" in
      *"default:"*) ;;
      "  --help "*) ;;
      *) missing+=("$line") ;;
    esac
  done < <(grep -E '^  --' "$help")
  "$EXE" run --help >"$TMP/run_help" 2>&1
  for o in output:DIR frames:DIR size:WxH follow:LINK shake:JOINT \
           torque-link:LINK torque-axis:X,Y,Z channels:PATTERN; do
    grep -q -- "^  --${o%%:*} ${o#*:}" "$TMP/run_help" \
      && ok "run --help: --${o%%:*} ${o#*:}" \
      || bad "run --help: --${o%%:*} is not shown as ${o#*:}"
  done
  grep -q -- '^  --help .*default:' "$TMP/run_help" \
    && bad "run --help: --help has a default" || ok "run --help: --help has no default"
  if [ $lines -lt 10 ]; then
    bad "sidcar rig --help: only $lines option lines"
  elif [ ${#missing[@]} -eq 0 ]; then
    ok "sidcar rig --help: all $lines option lines have default:"
  else
    for line in "${missing[@]}"; do
      bad "sidcar rig --help: no default: in '$(echo "$line" | tr -s ' ')'"
    done
  fi

  # physical quantities show their unit in brackets
  units=(
    "k N/m" "loss -" "omega1 1/s" "omega2 1/s" "freq Hz" "amp m"
    "duration s" "rate Hz" "stop-gap m" "stop-coef N/m^p"
    "offset m" "ramp s" "stop-exp -" "rebound-gap m" "rebound-coef N/m^p"
    "rebound-exp -" "ks N/m" "steady-from s"
  )
  for entry in "${units[@]}"; do
    opt=${entry%% *}
    unit=${entry#* }
    line=$(grep -E "^  --$opt( |$)" "$help")
    if [ -z "$line" ]; then
      bad "sidcar rig --help: --$opt is not listed"
    elif [ "$(echo "$line" | wc -l)" -ne 1 ]; then
      bad "sidcar rig --help: --$opt is listed more than once"
    elif [[ "$line" == *"[$unit]"* ]]; then
      ok "sidcar rig --help: --$opt [$unit]"
    else
      bad "sidcar rig --help: --$opt lacks [$unit]: '$(echo "$line" | tr -s ' ')'"
    fi
  done

  # the other options are listed too
  for opt in input curve stiffness scheme output summary plot help; do
    if grep -qE "^  --$opt( |$)" "$help"; then
      ok "sidcar rig --help lists --$opt"
    else
      bad "sidcar rig --help does not list --$opt"
    fi
  done
fi

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
