#!/usr/bin/env bash
# End to end against an older commit, on this machine, in this hour (issue
# 13's "at least 5x faster than today on the same machine"): builds
# COMMIT's sidcar (Release, tests off) in a scratch worktree, then runs the
# issue's job with each build in turn, REPEATS times alternated, and prints
# each process wall and the ratio of the best walls.
#   bench/e2e_against_commit.sh [COMMIT [REPEATS [BUILD_DIR]]]
# COMMIT defaults to bbc3878, the tree just before the first issue-13 work
# (2026-12-16); BUILD_DIR to build/ (this tree's Release build). The job:
#   sidcar run vehicles/global_car.urdf --scenario vehicles/startup_flat.yaml
#     --record-every 20   (each build with its own tree's files)
set -euo pipefail
commit=${1:-bbc3878}
repeats=${2:-3}
here=$(cd "$(dirname "$0")/.." && pwd)
build=${3:-$here/build}
if ! git -C "$here" rev-parse -q --verify "$commit^{commit}" >/dev/null; then
  echo "e2e_against_commit.sh: COMMIT '$commit' is not a commit of $here" >&2
  exit 2
fi
if ! [[ $repeats =~ ^[1-9][0-9]*$ ]]; then
  echo "e2e_against_commit.sh: REPEATS must be a whole number >= 1 (got '$repeats')" >&2
  exit 2
fi
if [[ ! -x $build/sidcar ]]; then
  echo "e2e_against_commit.sh: BUILD_DIR $build has no sidcar (build it first)" >&2
  exit 2
fi
scratch=$(mktemp -d /tmp/sidcar-e2e.XXXXXX)
trap 'git -C "$here" worktree remove --force "$scratch/old" >/dev/null 2>&1 || true; rm -rf "$scratch"' EXIT
git -C "$here" worktree add -q --detach "$scratch/old" "$commit"
cmake -S "$scratch/old" -B "$scratch/old/build" -DCMAKE_BUILD_TYPE=Release \
  -DBUILD_TESTING=OFF >/dev/null
cmake --build "$scratch/old/build" -j2 --target sidcar >/dev/null
job() { # tree exe out -> process wall [s]
  local t0 t1
  t0=$(date +%s.%N)
  (cd "$1" && "$2" run vehicles/global_car.urdf --scenario \
    vehicles/startup_flat.yaml --record-every 20 --output "$3" --quiet \
    >/dev/null)
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.6f", b - a }'
}
best_old=1e9 best_new=1e9
for ((r = 1; r <= repeats; ++r)); do
  o=$(job "$scratch/old" "$scratch/old/build/sidcar" "$scratch/out_old")
  n=$(job "$here" "$build/sidcar" "$scratch/out_new")
  printf 'round %d: %s %.3f s, this tree %.3f s\n' "$r" "$commit" "$o" "$n"
  best_old=$(awk -v a="$o" -v b="$best_old" 'BEGIN { print (a < b ? a : b) }')
  best_new=$(awk -v a="$n" -v b="$best_new" 'BEGIN { print (a < b ? a : b) }')
done
printf 'best: %s %.3f s, this tree %.3f s: %.2fx faster (issue 13 goal >= 5)\n' \
  "$commit" "$best_old" "$best_new" \
  "$(awk -v a="$best_old" -v b="$best_new" 'BEGIN { print a / b }')"
