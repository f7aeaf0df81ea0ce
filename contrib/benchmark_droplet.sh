#!/bin/bash
# Usage: [CASE=name] contrib/benchmark_droplet.sh [levels] [density ratios] [steps]
#   CASE            the case file prm/CASE.prm, default droplet_impact_rigid
#                   (droplet_impact_two_way: the coupled case)
#   levels          maximum refinement levels of the case,
#                   default "3 4 5" (finest cell R/16, R/32, R/64)
#   density ratios  rho_l / rho_g at the middle level, default "10 100 815"
#   steps           time steps per run, default 12
# The seed's drop on a rigid wall, run for a few CFL-controlled steps from
# the start (the air cushion forms; the preconditioner sees the density jump
# and the escaping air), on NP ranks (default 2). Prints one row per run:
# cells, DoFs, steps, Newton and FGMRES iterations, iterations per Newton
# step, seconds per step, peak memory. Nothing here is part of the test
# suite; the figures go into doc/fluid-validation.md.
set -e
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
levels="${1:-3 4 5}"
ratios="${2:-10 100 815}"
steps="${3:-12}"
case_name="${CASE:-droplet_impact_rigid}"
work="${BENCHMARK_DIR:-$IMPINGE_BUILD/benchmark_droplet}"
mkdir -p "$work"
cd "$work"
impinge_build > /dev/null

run_case()
{
  local level="$1" ratio="$2" name="${case_name}_level${1}_ratio${2}"
  local rho_g
  rho_g=$(/usr/bin/python3 -c "print(998.2 / $ratio)")
  impinge_benchmark_prm "$case_name" "$name" "$level"
  sed -i "s/set Gas density      = 1.225/set Gas density      = $rho_g/" "$name.prm"
  printf 'subsection Time stepping\n  set Maximum number of steps = %s\nend\n' "$steps" >> "$name.prm"
  printf 'subsection Output\n  set Progress = false\nend\n' >> "$name.prm"
  local start end line
  start=$(date +%s.%N)
  line=$(mpirun -np "${NP:-2}" "$IMPINGE_BUILD/impinge" "$name.prm" | grep '^benchmark:')
  end=$(date +%s.%N)
  /usr/bin/python3 - "$level" "$ratio" "$start" "$end" "$line" <<'PY'
import sys
level, ratio, start, end, line = sys.argv[1:6]
f = line.split()[1:]
d = {f[i]: float(f[i + 1]) for i in range(0, len(f) - 1, 2)}
wall = float(end) - float(start)
print(f"| {level} | {ratio} | {int(d['cells'])} | {int(d['dofs'])} | {int(d['steps'])} "
      f"| {int(d['newton'])} | {int(d['linear'])} | {d['linear'] / d['newton']:.1f} "
      f"| {wall / d['steps']:.2f} | {d['peak_memory_MB']:.0f} |")
PY
}

echo "| max level | rho_l/rho_g | cells (end) | DoFs (end) | steps | Newton | FGMRES | FGMRES/Newton | s/step | peak MB/rank |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for level in $levels; do run_case "$level" 815; done
middle=$(echo $levels | awk '{print $int((NF+1)/2)}')
for ratio in $ratios; do
  [ "$ratio" = 815 ] && continue
  run_case "$middle" "$ratio"
done
