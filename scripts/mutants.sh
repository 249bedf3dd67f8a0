#!/usr/bin/env bash
# Mutation testing of the core formulas and decisions (issue 18). Applies each mutant of
# scripts/mutants.txt (file | exact original text | replacement | test target | gtest
# filter) one at a time to the source tree, rebuilds only that test target in its own
# build directory (build-mutants, ccache), runs the tests named by the filter, restores the
# file, and prints whether the mutant was caught (a test failed) or survived. Last line:
# "N of M mutants caught". Exit status 0 only when every mutant is caught.
#   scripts/mutants.sh [list] [first-last]     e.g. scripts/mutants.sh scripts/mutants.txt 1-5
# Not part of .ci/run (it rebuilds ~40 times); docs/trust.md has its last full result.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
list=${1:-$root/scripts/mutants.txt}
range=${2:-}
bdir=${IMUALIGN_MUTANTS_BUILD:-$root/build-mutants}
log=$bdir/mutants.log
cd "$root"

if [[ ! -f $bdir/build.ninja ]]; then
  cmake -S . -B "$bdir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
    -DIMUALIGN_BUILD_PYTHON=OFF -DIMUALIGN_BUILD_BENCH=OFF >/dev/null
fi
mkdir -p "$bdir"
: >"$log"

# The mutants: parsed and checked (each original text occurs exactly once) before any change.
mapfile -t lines < <(grep -v '^[[:space:]]*#' "$list" | grep -v '^[[:space:]]*$')
total=${#lines[@]}
first=1 last=$total
if [[ -n $range ]]; then first=${range%-*}; last=${range#*-}; fi
python3 - "$list" <<'PY'
import sys
bad = 0
for no, line in enumerate(l for l in open(sys.argv[1]).read().splitlines() if l.strip() and not l.lstrip().startswith('#')):
    parts = line.split('|')
    if len(parts) != 5:
        print(f"mutant {no + 1}: expected 5 '|'-separated fields, found {len(parts)}"); bad += 1; continue
    f, orig, repl = parts[:3]
    n = open(f).read().count(orig)
    if n != 1 or orig == repl:
        print(f"mutant {no + 1}: '{orig}' occurs {n} times in {f} (must be exactly once)"); bad += 1
sys.exit(1 if bad else 0)
PY

targets=$(printf '%s\n' "${lines[@]}" | cut -d'|' -f4 | sort -u | tr '\n' ' ')
echo "building the unmutated targets: $targets"
cmake --build "$bdir" -j 2 --target $targets >>"$log" 2>&1

# Baseline: every test filter must pass on the unmutated tree, or a "caught" means nothing.
while IFS='|' read -r target filter; do
  if ! "$bdir/tests/$target" --gtest_filter="$filter" >>"$log" 2>&1; then
    echo "baseline: $target --gtest_filter='$filter' fails without any mutant (see $log)" >&2
    exit 2
  fi
done < <(printf '%s\n' "${lines[@]:first-1:last-first+1}" | cut -d'|' -f4,5 | sort -u)
echo "baseline: every test filter passes on the unmutated tree"

backup=""
current=""
restore() {
  if [[ -n $current ]]; then cp "$backup" "$current"; touch "$current"; current=""; fi
}
trap restore EXIT INT TERM
backup=$(mktemp)

caught=0 run=0
for ((i = first; i <= last; ++i)); do
  IFS='|' read -r file orig repl target filter <<<"${lines[i - 1]}"
  cp -p "$file" "$backup"
  current=$file
  python3 - "$file" "$orig" "$repl" <<'PY'
import sys
f, o, r = sys.argv[1:4]
s = open(f).read()
assert s.count(o) == 1
open(f, 'w').write(s.replace(o, r, 1))
PY
  run=$((run + 1))
  start=$SECONDS
  if ! cmake --build "$bdir" -j 2 --target "$target" >>"$log" 2>&1; then
    verdict="INVALID (does not build)"
  elif "$bdir/tests/$target" --gtest_filter="$filter" >>"$log" 2>&1; then
    verdict="SURVIVED"
  else
    verdict="caught"
    caught=$((caught + 1))
  fi
  # restore the original (same content: the next build is a ccache hit)
  cp "$backup" "$file"
  touch "$file"
  current=""
  printf 'mutant %2d %-8s %s: %s -> %s [%s %s, %d s]\n' "$i" "$verdict" "$file" "$orig" "$repl" "$target" "$filter" $((SECONDS - start))
done
rm -f "$backup"
git -C "$root" diff --quiet -- src include || { echo "the source tree differs from git after restoring" >&2; exit 2; }
echo "$caught of $run mutants caught"
[[ $caught -eq $run ]]
