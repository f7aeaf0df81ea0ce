#!/bin/bash
# Usage: contrib/benchmark_seed_resolution.sh [interface level, default 7] [extra.prm]
# The seed case two-way coupled at the seed's resolution, timed against the
# seed's solver on the same cores in the same hour:
#   1. interFoam at a uniform 4 um (contrib/interfoam_seed/run.sh 4e-6 2),
#   2. prm/droplet_impact_two_way_fine.prm with <Mesh refinement/Interface
#      level> set (7: the whole interface band at 0.98 um; 6: the case
#      file, 0.98 um in the contact zone only) and extra.prm appended,
#      on 2 ranks to t* = 0.05,
#   3. interFoam again.
# The machine's speed can change within an hour; the two interFoam runs
# bracket it. interFoam's 1 um time is extrapolated from its 4 um time by
# the factor 90.25 measured on these cores (doc/benchmarks.md, "The seed's
# solver on the same cores"). Prints the times, impinge's counts and peaks
# and the two ratios. Needs Debian's openfoam package (v1912); about 30 min
# with the whole band. Work directory: $BENCHMARK_DIR, default
# $IMPINGE_BUILD/benchmark_seed_resolution.
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
level="${1:-7}"
extra="${2:-}"
work="${BENCHMARK_DIR:-$IMPINGE_BUILD/benchmark_seed_resolution}"
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
[ -z "$extra" ] || extra="$(cd "$(dirname "$extra")" && pwd)/$(basename "$extra")"
mkdir -p "$work"
cd "$work"
impinge_build > /dev/null

interfoam_time()
{
  "$IMPINGE_ROOT/contrib/interfoam_seed/run.sh" 4e-6 2 |
    sed -n 's/.*wall time \([0-9.]*\) s.*/\1/p'
}

name="two_way_level$level"
sed -e "s/set Interface level            = 6/set Interface level            = $level/" \
    -e "s#output/droplet_impact_two_way_fine#$name#g" \
    "$IMPINGE_ROOT/prm/droplet_impact_two_way_fine.prm" > "$name.prm"
printf 'subsection Output\n  set Progress = false\nend\n' >> "$name.prm"
[ -z "$extra" ] || cat "$extra" >> "$name.prm"

before=$(interfoam_time)
rm -rf "$name"
start=$(date +%s.%N)
mpirun -np 2 "$IMPINGE_BUILD/impinge" "$name.prm" > "$name.log"
end=$(date +%s.%N)
after=$(interfoam_time)

/usr/bin/python3 - "$before" "$after" "$start" "$end" "$name.log" <<'PY'
import sys
before, after, start, end = map(float, sys.argv[1:5])
log = open(sys.argv[5]).read().splitlines()
wall = end - start
bench = next(l for l in log if l.startswith("benchmark:")).split()[1:]
d = {bench[i]: bench[i + 1] for i in range(0, len(bench) - 1, 2)}
print(f"interFoam at 4 um: {before:.1f} s before, {after:.1f} s after")
print(f"impinge: {wall:.0f} s, {d['steps']} steps, {d['newton']} Newton updates, "
      f"{d['linear']} FGMRES iterations, peak memory {float(d['peak_memory_MB']):.0f} MB per rank")
for l in log:
    if l.strip().startswith(("solid:", "liquid volume")):
        print(" ", l.strip())
for t in (before, after):
    print(f"against interFoam's extrapolated 1 um time from {t:.1f} s: "
          f"1/{90.25 * t / wall:.2f}")
PY
