#!/usr/bin/env bash
# Bad input to `sidcar rig`: every case must exit with status 2, print a
# message naming the file:line or the option, and leave no output file (and
# no temporary *.tmp.* file) behind. One valid file (CRLF, header, comments,
# blank lines, comma+space separators) must run and give the expected CSV.
#
# usage: rig_bad_input.sh SIDCAR_EXE WORKDIR
set -u

if [ $# -ne 2 ]; then
  echo "usage: $0 SIDCAR_EXE WORKDIR" >&2
  exit 2
fi
EXE=$1
WORK=$2
if [ ! -x "$EXE" ]; then
  echo "$0: '$EXE' is not an executable" >&2
  exit 2
fi
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sc_work_dir "$WORK"

n=0


# Temporary files the output code leaves beside a target, anywhere in WORK.
leftovers() { find "$WORK" -name '*.tmp.*' -print; }

# check NAME OUT PNG FRAGMENT... :: ARGS...
# Runs `sidcar rig --output OUT [--plot PNG] ARGS...` (PNG "" for none) and
# expects exit 2, every FRAGMENT in stderr, nothing on stdout, no file at
# OUT or PNG, no *.tmp.* left in WORK.
check() {
  local name=$1 out=$2 png=$3
  shift 3
  local frags=()
  while [ $# -gt 0 ] && [ "$1" != "::" ]; do
    frags+=("$1")
    shift
  done
  shift # the ::
  local err="$WORK/stderr_$n.txt" std="$WORK/stdout_$n.txt"
  local cmd=("$EXE" rig --output "$out")
  [ -n "$png" ] && cmd+=(--plot "$png")
  cmd+=("$@")
  "${cmd[@]}" >"$std" 2>"$err"
  local rc=$? why=()
  [ $rc -eq 2 ] || why+=("exit status $rc, expected 2")
  local f
  for f in "${frags[@]}"; do
    grep -qF -- "$f" "$err" || why+=("stderr lacks '$f'")
  done
  [ -s "$std" ] && why+=("wrote to stdout")
  [ -e "$out" ] && why+=("left $out")
  [ -n "$png" ] && [ -e "$png" ] && why+=("left $png")
  local left
  left=$(leftovers)
  [ -n "$left" ] && why+=("left temporary files: $(echo $left)")
  if [ ${#why[@]} -eq 0 ]; then
    ok "$name: $(head -c 200 "$err" | head -n 1)"
  else
    local IFS=';'
    bad "$name: ${why[*]}; stderr: $(head -c 300 "$err" | tr '\n' ' ')"
    rm -f -- "$out" $left
    [ -n "$png" ] && rm -f -- "$png"
  fi
  n=$((n + 1))
}

# The common case: a fresh output path out_N.csv (and out_N.png with --plot).
bad_case() { # NAME FRAGMENT... :: ARGS...
  check "$1" "$WORK/out_$n.csv" "" "${@:2}"
}
bad_case_plot() { # NAME FRAGMENT... :: ARGS...
  check "$1 (with --plot)" "$WORK/out_$n.csv" "$WORK/out_$n.png" "${@:2}"
}

ELEM=(--k 1000 --loss 0.2 --omega1 1)
GEN=(--freq 2 --amp 0.01 --duration 1 --rate 200)

w() { printf "$2" >"$WORK/$1"; } # w FILE PRINTF-FORMAT

# A valid displacement history and a valid backbone table.
w good.csv 't,x\n0,0\n0.01,0.001\n0.02,0.002\n0.03,0.001\n'
w good_curve.csv 'x,f\n-0.02,-30\n0,0\n0.01,10\n0.02,40\n'

# --- bad files -------------------------------------------------------------
w bad_order.csv 't,x\n0,0\n0.1,0.001\n0.05,0.002\n0.2,0\n'
bad_case "rows out of time order" "bad_order.csv:4:" :: \
  --input "$WORK/bad_order.csv" "${ELEM[@]}"
bad_case_plot "rows out of time order" "bad_order.csv:4:" :: \
  --input "$WORK/bad_order.csv" "${ELEM[@]}"

w equal_times.csv '# t x\n0 0\n\n0.1 0.001\n0.1 0.002\n'
bad_case "equal times" "equal_times.csv:5:" "line 4" :: \
  --input "$WORK/equal_times.csv" "${ELEM[@]}"

w non_numeric.csv 't,x\n0,0\n0.1,abc\n0.2,0\n'
bad_case "non-numeric field" "non_numeric.csv:3:" "abc" :: \
  --input "$WORK/non_numeric.csv" "${ELEM[@]}"
bad_case_plot "non-numeric field" "non_numeric.csv:3:" :: \
  --input "$WORK/non_numeric.csv" "${ELEM[@]}"

w late_header.csv '0,0\n0.1,0\nt,x\n0.2,0\n'
bad_case "header after data" "late_header.csv:3:" :: \
  --input "$WORK/late_header.csv" "${ELEM[@]}"

w nan.csv '0,0\n0.1,nan\n0.2,0\n'
bad_case "NaN" "nan.csv:2:" "finite" :: --input "$WORK/nan.csv" "${ELEM[@]}"

w nan_first.csv 'NaN,0\n0.1,0\n0.2,0\n'
bad_case "NaN in the first row" "nan_first.csv:1:" "finite" :: \
  --input "$WORK/nan_first.csv" "${ELEM[@]}"

w inf.csv '0,0\n0.1,0\n0.2,-inf\n'
bad_case "inf" "inf.csv:3:" "finite" :: --input "$WORK/inf.csv" "${ELEM[@]}"

w overflow.csv '0,0\n0.1,1e999\n'
bad_case "overflow to inf" "overflow.csv:2:" "finite" :: \
  --input "$WORK/overflow.csv" "${ELEM[@]}"

: >"$WORK/empty.csv"
bad_case "empty file" "empty.csv" "no data rows" :: \
  --input "$WORK/empty.csv" "${ELEM[@]}"

w header_only.csv '# a history with no rows\nt [s], x [m]\n\n# end\n'
bad_case "only header and comments" "header_only.csv" "no data rows" :: \
  --input "$WORK/header_only.csv" "${ELEM[@]}"

w one_row.csv 't,x\n0,0\n'
bad_case "a single row" "one_row.csv" "at least 2" :: \
  --input "$WORK/one_row.csv" "${ELEM[@]}"

w columns.csv 't,x\n0,0\n0.1,0.001,5\n'
bad_case "wrong column count" "columns.csv:3:" "expected 2 columns (t, x)" :: \
  --input "$WORK/columns.csv" "${ELEM[@]}"

w one_column.csv '0\n0.1\n'
bad_case "one column" "one_column.csv:1:" "columns" :: \
  --input "$WORK/one_column.csv" "${ELEM[@]}"

w empty_field.csv '0,0\n1,,2\n'
bad_case "empty field" "empty_field.csv:2:" "empty field" :: \
  --input "$WORK/empty_field.csv" "${ELEM[@]}"

w trailing_comma.csv '0,0\n0.1,0.001,\n'
bad_case "trailing comma" "trailing_comma.csv:2:" "empty field" :: \
  --input "$WORK/trailing_comma.csv" "${ELEM[@]}"

printf '0,0\n0.1\0,0\n' >"$WORK/nul.csv"
bad_case "NUL byte" "nul.csv:2:" :: --input "$WORK/nul.csv" "${ELEM[@]}"

# a spreadsheet's export in a decimal-comma locale, an editor's BOM
w semicolon.csv 't;x\n0;0\n0,01;0,001\n'
bad_case "';' separated" "semicolon.csv:1:" \
  "';' is not a column separator: use commas or spaces" :: \
  --input "$WORK/semicolon.csv" "${ELEM[@]}"
w semicolon_late.csv '# t, x\n0,0\n0.01;0.001\n'
bad_case "';' on a later line" "semicolon_late.csv:3:" \
  "';' is not a column separator" :: \
  --input "$WORK/semicolon_late.csv" "${ELEM[@]}"
printf '\xef\xbb\xbft,x\n0,0\n0.01,0.001\n' >"$WORK/bom.csv"
bad_case "UTF-8 byte-order mark" "bom.csv:1:" \
  "a UTF-8 byte-order mark: save the file without it" :: \
  --input "$WORK/bom.csv" "${ELEM[@]}"
printf '\xef\xbb\xbfx,f\n-0.02,-30\n0,0\n0.02,40\n' >"$WORK/bom_curve.csv"
bad_case "UTF-8 byte-order mark in --curve" "bom_curve.csv:1:" \
  "byte-order mark" :: --input "$WORK/good.csv" --curve "$WORK/bom_curve.csv" \
  --loss 0.2 --omega1 1

bad_case "missing input file" "no_such.csv" "cannot open" :: \
  --input "$WORK/no_such.csv" "${ELEM[@]}"

mkdir -p "$WORK/a_directory"
bad_case "input is a directory" "a_directory" :: \
  --input "$WORK/a_directory" "${ELEM[@]}"

# --- bad options -----------------------------------------------------------
bad_case "unknown option" "--bogus" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --bogus 1
bad_case "single-dash option" "-k" :: \
  --input "$WORK/good.csv" -k 1000 --loss 0.2 --omega1 1
bad_case "option given twice" "--k" "twice" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --k 2000
bad_case "negative loss" "--loss" :: \
  --input "$WORK/good.csv" --k 1000 --loss -0.2 --omega1 1
bad_case "missing --loss" "--loss" :: \
  --input "$WORK/good.csv" --k 1000 --omega1 1
bad_case "negative omega1" "--omega1" :: \
  --input "$WORK/good.csv" --k 1000 --loss 0.2 --omega1 -1
bad_case "negative k" "--k" :: \
  --input "$WORK/good.csv" --k -1000 --loss 0.2 --omega1 1
bad_case "missing value (--k last)" "--k" "value" :: \
  --input "$WORK/good.csv" --loss 0.2 --omega1 1 --k
bad_case "non-number value" "--k" "abc" :: \
  --input "$WORK/good.csv" --k abc --loss 0.2 --omega1 1
bad_case "non-finite value" "--k" "finite" :: \
  --input "$WORK/good.csv" --k inf --loss 0.2 --omega1 1
bad_case "missing --k and --curve" "--k" :: \
  --input "$WORK/good.csv" --loss 0.2 --omega1 1
bad_case "--freq 0" "--freq" :: \
  --freq 0 --amp 0.01 --duration 1 --rate 200 "${ELEM[@]}"
bad_case "generator option missing" "--rate" :: \
  --freq 2 --amp 0.01 --duration 1 "${ELEM[@]}"
bad_case "--rate 0" "--rate" :: \
  --freq 2 --amp 0.01 --duration 1 --rate 0 "${ELEM[@]}"
bad_case "too many samples" "--duration" "--rate" :: \
  --freq 2 --amp 0.01 --duration 1e6 --rate 1e6 "${ELEM[@]}"
bad_case "both --input and --freq" "--freq" "--input" :: \
  --input "$WORK/good.csv" --freq 2 "${ELEM[@]}"
bad_case "--stiffness bogus" "--stiffness" "bogus" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --stiffness bogus
bad_case "--stiffness fixed without --ks" "--ks" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --stiffness fixed
bad_case "--ks without --stiffness fixed" "--ks" "--stiffness" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --ks 500
bad_case "--scheme bogus" "--scheme" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --scheme bogus
bad_case "--states without --scheme ladder" "--states" "--scheme ladder" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --states 4
bad_case "--states 0" "--states" "1..16" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --scheme ladder --omega2 100 --states 0
bad_case "--scheme ladder without a band" "omega2" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --scheme ladder
bad_case "--stop-gap without --stop-coef" "--stop-coef" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --stop-gap 0.01
bad_case "--rebound-coef without --rebound-gap" "--rebound-gap" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --rebound-coef 1e6
bad_case "--stop-exp 0.5" "--stop-exp" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --stop-gap 0.01 --stop-coef 1e6 \
  --stop-exp 0.5
bad_case "--stop-exp alone" "--stop-exp" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --stop-exp 3
bad_case "--stop-coef negative" "--stop-coef" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" --stop-gap 0.01 --stop-coef -1

w bad_curve.csv 'x,f\n-0.01,-10\n0,0\n0.02,20\n0.01,10\n'
bad_case "--curve with non-monotone x" "bad_curve.csv:5:" :: \
  --input "$WORK/good.csv" --curve "$WORK/bad_curve.csv" --loss 0.2 \
  --omega1 1
bad_case_plot "--curve with non-monotone x" "bad_curve.csv:5:" :: \
  --input "$WORK/good.csv" --curve "$WORK/bad_curve.csv" --loss 0.2 \
  --omega1 1
bad_case "--curve with --k" "--k" "--curve" :: \
  --input "$WORK/good.csv" --curve "$WORK/good_curve.csv" "${ELEM[@]}"
bad_case "--curve with --stop-gap" "--stop-gap" "--curve" :: \
  --input "$WORK/good.csv" --curve "$WORK/good_curve.csv" --loss 0.2 \
  --omega1 1 --stop-gap 0.01 --stop-coef 1e6
bad_case "--curve missing file" "no_curve.csv" :: \
  --input "$WORK/good.csv" --curve "$WORK/no_curve.csv" --loss 0.2 \
  --omega1 1

check "output into a missing directory" "$WORK/nodir/out_$n.csv" "" \
  "nodir" "--output" :: --input "$WORK/good.csv" "${ELEM[@]}"
check "plot into a missing directory" "$WORK/out_$n.csv" \
  "$WORK/nodir/out_$n.png" "nodir" "--plot" :: \
  --input "$WORK/good.csv" "${ELEM[@]}"
bad_case "positional stray argument" "stray" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" stray
bad_case "positional after --" "x.csv" :: \
  --input "$WORK/good.csv" "${ELEM[@]}" -- x.csv

# A failed run leaves an existing output file as it was.
echo "previous contents" >"$WORK/keep.csv"
"$EXE" rig --output "$WORK/keep.csv" --input "$WORK/bad_order.csv" \
  "${ELEM[@]}" >/dev/null 2>"$WORK/stderr_keep.txt"
rc=$?
if [ $rc -eq 2 ] && [ "$(cat "$WORK/keep.csv")" = "previous contents" ] &&
   [ -z "$(leftovers)" ]; then
  ok "existing output kept on failure"
else
  bad "existing output kept on failure: exit $rc, keep.csv now" \
      "'$(head -c 100 "$WORK/keep.csv")', leftovers: $(leftovers)"
fi
rm -f -- "$WORK/keep.csv"

# --- a valid file ------------------------------------------------------------
# comma+space separators, a header, '#' comments full-line and trailing,
# CRLF line endings, blank lines: 6 data rows give 5 CSV rows.
sed 's/$/\r/' >"$WORK/valid.csv" <<'EOF'
# displacement history, by hand

t [s], x [m]
# rows:
0, 0
0.01, 0.001

0.02,  0.002 # peak
0.03, 0.001
  0.04 , 0
0.05, -0.001

EOF
data_rows=6
valid() { # NAME OUT ARGS...: exit 0, the header, data_rows - 1 rows
  local name=$1 out=$2
  shift 2
  local why=()
  "$EXE" rig --input "$WORK/valid.csv" "${ELEM[@]}" "$@" \
    >"$WORK/valid_stdout.txt" 2>"$WORK/valid_stderr.txt"
  local rc=$?
  [ $rc -eq 0 ] || why+=("exit status $rc")
  [ -s "$WORK/valid_stderr.txt" ] && why+=("wrote to stderr")
  if [ -f "$out" ]; then
    local header rows
    header=$(head -n 1 "$out")
    rows=$(($(wc -l <"$out") - 1))
    [ "$header" = "t[s],x[m],v[m/s],f[N]" ] || why+=("header '$header'")
    [ "$rows" -eq $((data_rows - 1)) ] ||
      why+=("$rows rows, expected $((data_rows - 1))")
    grep -q $'\r' "$out" && why+=("CR in the output")
    # rows i = 0..4 hold t = x-sample i: t = 0.01 i, 4 finite fields
    awk -F, 'NR > 1 { t = 0.01 * (NR - 2); d = $1 - t
                      if (NF != 4 || d > 1e-12 || d < -1e-12) exit 1 }' \
      "$out" || why+=("rows are not t = 0, 0.01, ... with 4 fields")
  else
    why+=("no file $out")
  fi
  [ -z "$(leftovers)" ] || why+=("left temporary files: $(leftovers)")
  if [ ${#why[@]} -eq 0 ]; then
    ok "$name"
  else
    local IFS=';'
    bad "$name: ${why[*]}; stderr: $(head -c 300 "$WORK/valid_stderr.txt")"
  fi
}
valid "valid file (CRLF, header, comments, blank lines)" \
  "$WORK/valid_out.csv" --output "$WORK/valid_out.csv"
# the CSV to standard output
"$EXE" rig --input "$WORK/valid.csv" "${ELEM[@]}" >"$WORK/valid_stdout.csv" \
  2>"$WORK/valid_stderr.txt"
rc=$?
if [ $rc -eq 0 ] && cmp -s "$WORK/valid_stdout.csv" "$WORK/valid_out.csv"; then
  ok "valid file, CSV to stdout is the same"
else
  bad "valid file, CSV to stdout: exit $rc or differs from --output"
fi
# an existing output file is replaced whole
echo "old" >"$WORK/valid_out2.csv"
valid "valid file over an existing output" "$WORK/valid_out2.csv" \
  --output "$WORK/valid_out2.csv"

# with --plot, where gnuplot can write PNGs (not counted otherwise)
if command -v gnuplot >/dev/null 2>&1 &&
   gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1; then
  valid "valid file with --plot" "$WORK/valid_out3.csv" \
    --output "$WORK/valid_out3.csv" --plot "$WORK/valid_out3.png"
  if [ "$(head -c 4 "$WORK/valid_out3.png" 2>/dev/null | tail -c 3)" = "PNG" ]
  then
    ok "valid file with --plot: a PNG"
  else
    bad "valid file with --plot: no PNG at $WORK/valid_out3.png"
  fi
else
  echo "skip valid file with --plot: no gnuplot with pngcairo"
fi

sc_done
