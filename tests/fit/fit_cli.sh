#!/usr/bin/env bash
# sidcar fit on the command line: the appendix's loops as measured data
# (the script's k, stop and tg(phi) within 1 %), the printed element, the
# JSON and the plot; viscous data warned about; bad input exit 2 with the
# option or file:line; a fit that cannot converge exit 1; same inputs,
# same bytes.
# usage: fit_cli.sh SIDCAR REFERENCE_DIR WORK_DIR
set -u
sidcar=$1 ref=$2 work=$3
. "$(dirname "$0")/../lib.sh"
sc_work_dir "$work"
cd "$work" || exit 2

loops="$ref/ref_20hz.txt,$ref/ref_40hz.txt,$ref/ref_60hz.txt"
"$sidcar" fit --history "$loops" --backbone stop --omega2 free \
  --json a.json --plot a.png >a.out 2>a.err
rc=$?
[ $rc -eq 0 ] && ok "appendix loops: exit 0" || bad "appendix loops: exit $rc: $(cat a.err)"
# The script: k1 = (2 pi 2)^2 400, stop 2 (x - 0.03)^2 1e6, csi1 = 0.4.
python3 - a.json <<'EOF' && ok "appendix: k, stop, tg(phi) within 1 %" || bad "appendix parameters"
import json, math, sys
d = json.load(open(sys.argv[1]))
v = {p["name"]: p["value"] for p in d["parameters"]}
want = {"k": (2 * math.pi * 2) ** 2 * 400, "loss": 0.4, "stop-gap": 0.03,
        "stop-coef": 2e6, "stop-exp": 2.0}
bad = [(n, v[n], w) for n, w in want.items() if abs(v[n] / w - 1) > 0.01]
print("\n".join(f"  {n} = {x:.6g}, script {w:.6g}" for n, x, w in bad))
sys.exit(1 if bad or not d["converged"] else 0)
EOF
grep -q '<sidcar:sid joint="JOINT" k="63' a.out && grep -Eq '<stop side="compression" gap="0\.0(3"|299)' a.out &&
  ok "the element is printed" || bad "no element: $(cat a.out)"
[ "$(head -c 4 a.png | od -An -c | tr -d ' ')" = "211PNG" ] && ok "plot is a PNG" || bad "plot"

# Same inputs, byte-identical outputs.
"$sidcar" fit --history "$loops" --backbone stop --omega2 free --json b.json >b.out 2>/dev/null
cmp -s a.json b.json && cmp -s a.out b.out && ok "deterministic" || bad "two runs differ"

# Viscous data: tg = 0.05 f [Hz] from 1 to 10 Hz, |K*| = k sqrt(1 + tg^2).
python3 - <<'EOF' >viscous.csv
import math
print("f[Hz],X[m],preload[m],K[N/m],loss[deg]")
for i in range(7):
    f = 10 ** (i / 6)
    tg = 0.05 * f
    print(f"{f:.6g},0.001,0,{2e5 * math.sqrt(1 + tg * tg):.6g},{math.degrees(math.atan(tg)):.6g}")
EOF
"$sidcar" fit --sine viscous.csv >v.out 2>v.err
rc=$?
[ $rc -eq 0 ] && grep -q "does not describe these data" v.err && grep -q "a rate-dependent material" v.err &&
  ok "viscous data: warned" || bad "viscous data: exit $rc, $(cat v.err)"

# Bad input: exit 2, naming the option or file:line, no output left.
expect2() { # NAME PATTERN ARGS...
  local name=$1 pattern=$2
  shift 2
  rm -f out.json
  "$sidcar" fit "$@" --json out.json >/dev/null 2>err.txt
  local rc=$?
  if [ $rc -eq 2 ] && grep -q -- "$pattern" err.txt && [ ! -e out.json ]; then
    ok "$name"
  else
    bad "$name: exit $rc, $(cat err.txt)"
  fi
}
printf 'f,X,preload,K,loss\n10,0.001,0,2e5,10\n20,0.001,0,2e5,95\n' >angle.csv
printf '10,0.001,0,2e5\n' >short.csv
expect2 "no data" "give the data" --backbone stop
expect2 "missing file" "nofile.csv" --sine nofile.csv
expect2 "loss angle out of range at file:line" "angle.csv:3" --sine angle.csv
expect2 "a row with 4 numbers" "short.csv:1" --sine short.csv
expect2 "unknown parameter" "option --fix: no parameter 'kk'" --sine viscous.csv --fix kk=1
expect2 "fixed value not a number" "option --fix: 'k=abc'" --sine viscous.csv --fix k=abc
expect2 "bound lo >= hi" "option --bound" --sine viscous.csv --bound k=2:1
expect2 "tied omega2" "omega2 is tied" --sine viscous.csv --start omega2=1
expect2 "table-x without table" "option --table-x needs --backbone table" --sine viscous.csv --table-x 0,1
expect2 "table-x not increasing" "must increase" --sine viscous.csv --backbone table --table-x 0,1,0.5
expect2 "from without history" "option --from needs --history" --sine viscous.csv --from 1
expect2 "the ladder is no SID law" "option --scheme" --sine viscous.csv --scheme ladder
expect2 "start outside the range" "parameter 'loss'" --sine viscous.csv --start loss=-1
printf '10,0.001,0,2e5,10\n' >one.csv
expect2 "too few data" "free parameters" --sine one.csv

# A fit that runs out of evaluations: exit 1, the values printed.
"$sidcar" fit --history "$loops" --backbone stop --max-evals 5 >m.out 2>m.err
rc=$?
[ $rc -eq 1 ] && grep -q "did not converge" m.err && grep -q "NOT converged" m.out &&
  ok "out of evaluations: exit 1" || bad "out of evaluations: exit $rc, $(cat m.err)"

sc_done
