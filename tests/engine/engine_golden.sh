#!/usr/bin/env bash
# Acceptance 7 of issue 5: a golden run of vehicles/engine_start.yaml.
# The mount forces (force_world x, y, z of every mount, every 5 ms) are
# compared with tests/engine/golden/engine_start_mounts.csv, and a rerun is
# byte-identical. Usage: engine_golden.sh SIDCAR_EXE SOURCE_DIR WORKDIR
# [--update] (--update rewrites the golden file from this run).
#
# Tolerance: |value - golden| <= 1 N + 2% of the column's peak-to-peak
# range over the run. Why: the run is deterministic, so on the machine
# that wrote the golden file the difference is 0 (and the rerun check
# below is exact). Another compiler, libm or instruction selection changes
# the last bits of pow/exp/sqrt; the mechanism and the governor are damped,
# so such differences stay tiny: perturbing the block mass by 1e-9 (far
# more than round-off) used 4e-6 of the tolerance, the compression ratio by
# 1e-10 used 3e-7. A physical change does not hide under it: a 5% softer
# gearbox mount exceeds the tolerance 2.7 times, a 2 degree later spark
# 4.2 times (measured when the golden file was written, docs/engine.md).
set -u
exe=$1 src=$2 work=$3 update=${4:-}
golden=$src/tests/engine/golden/engine_start_mounts.csv
rm -rf "$work" && mkdir -p "$work"
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; }
run() {
  "$exe" run "$src/vehicles/powertrain.urdf" --scenario \
    "$src/vehicles/engine_start.yaml" --record-every 50 --output "$1" \
    > "$1.out" 2> "$1.err"
}
# the mount force columns of a run, time first
mounts() {
  awk -F, 'NR == 1 { n = 0; for (i = 1; i <= NF; ++i)
                       if (i == 1 || $i ~ /^mount_.*\.force_world_[xyz]\[N\]$/)
                         c[++n] = i }
           { line = $(c[1]); for (k = 2; k <= n; ++k) line = line "," $(c[k])
             print line }' "$1/channels.csv"
}
run "$work/a"; rc=$?
[[ $rc -eq 0 ]] && ok "engine_start runs" || bad "engine_start exits $rc: $(cat "$work/a.err")"
run "$work/b"
cmp -s "$work/a/channels.csv" "$work/b/channels.csv" \
  && ok "a rerun is byte-identical" || bad "reruns differ"
mounts "$work/a" > "$work/mounts.csv"
if [[ $update == --update ]]; then
  cp "$work/mounts.csv" "$golden" && echo "wrote $golden"
fi
ncol=$(head -1 "$work/mounts.csv" | tr ',' '\n' | wc -l)
[[ $ncol -eq 13 ]] && ok "12 mount force columns" || bad "columns: $ncol"
if [[ ! -f $golden ]]; then
  bad "no golden file $golden"
else
  result=$(awk -F, 'NR == FNR { g[FNR] = $0; ng = FNR; next }
    FNR == 1 { if ($0 != g[1]) { print "header differs"; exit } next }
    { split(g[FNR], gv, ",")
      for (i = 1; i <= NF; ++i) {
        v[FNR, i] = $i; w[FNR, i] = gv[i]
        if (FNR == 2 || gv[i] < lo[i]) lo[i] = gv[i]
        if (FNR == 2 || gv[i] > hi[i]) hi[i] = gv[i]
      }
      nr = FNR; nf = NF }
    END { if (nr != ng) { print "rows " nr " vs golden " ng; exit }
      worst = 0
      for (r = 2; r <= nr; ++r) for (i = 2; i <= nf; ++i) {
        d = v[r, i] - w[r, i]; if (d < 0) d = -d
        tol = 1 + 0.02 * (hi[i] - lo[i])
        if (d / tol > worst) { worst = d / tol; at = "row " r " column " i }
      }
      printf "%.3g %s\n", worst, at }' "$golden" "$work/mounts.csv")
  ratio=${result%% *}
  if awk -v r="$ratio" 'BEGIN { exit !(r + 0 <= 1 && r ~ /^[0-9.e+-]+$/) }'; then
    ok "mount forces match the golden run (worst |diff| / tolerance $result)"
  else
    bad "mount forces differ from the golden run: $result"
  fi
fi
# the plots of the run (gnuplot), where gnuplot is installed
if command -v gnuplot >/dev/null; then
  bash "$src/tools/plot_engine.sh" "$work/a" > "$work/plot.out" 2>&1 &&
    [[ -s $work/a/mount_forces.png && -s $work/a/engine_speed.png ]] \
    && ok "tools/plot_engine.sh draws mount_forces.png and engine_speed.png" \
    || bad "plot_engine.sh: $(cat "$work/plot.out")"
fi
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
