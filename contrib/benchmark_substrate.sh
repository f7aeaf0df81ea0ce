#!/bin/bash
# Usage: contrib/benchmark_substrate.sh [levels] [solvers] [steps]
#   levels   global refinement levels, default "3 4 5 6", plus "adaptive"
#   solvers  default "fgmres direct"
#   steps    time steps per run, default 3
# The axisymmetric Ti-6Al-4V substrate (4 x 5 coarse cells of 0.5 mm) under
# a Gaussian surface pressure, refined globally or adaptively, on NP ranks
# (default 2). The time step follows the finest cell at a P-wave Courant
# number c_P dt / h = 1 (dt = 10 ns on level 3, halved per level), as a
# CFL-controlled run refines in space and time together. Prints one table row per run: DoFs, seconds for setup,
# assembly, preconditioner setup and Krylov solve, Newton and linear
# iterations, peak memory. Nothing here is part of the test suite.
set -e
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
levels="${1:-3 4 5 6 adaptive}"
solvers="${2:-fgmres direct}"
steps="${3:-3}"
work="${BENCHMARK_DIR:-$IMPINGE_BUILD/benchmark}"
mkdir -p "$work"
cd "$work"

write_case()
{
  local level="$1" solver="$2" file="$3"
  local refinements="$level" adapt="" max_level="$level"
  if [ "$level" = adaptive ]; then
    refinements=3; max_level=6
    adapt="  set Refinement interval = 1
  set Refine fraction = 0.2
  set Coarsen fraction = 0.05
  set Kelly field = velocity
  set Refinement regions = 0, -2.5e-4, 2.5e-4, 0, 6"
  fi
  local dt
  dt=$(/usr/bin/python3 -c "print(1e-8 / 2 ** ($max_level - 3))")
  local method="fgmres"
  [ "$solver" = direct ] && method="direct"
  cat > "$file" <<PRM
subsection Geometry
  set Coordinate system = axisymmetric
  set Fluid region      = false
  set Width             = 2e-3
  set Solid height      = 2.5e-3
  set Coarse cell size  = 5e-4
end
subsection Mesh refinement
  set Initial global refinements = $refinements
  set Maximum level = $max_level
$adapt
end
subsection Time stepping
  set Time step = $dt
  set End time  = $(/usr/bin/python3 -c "print($steps * $dt)")
end
subsection Linear solver
  set Method        = $method
  set Direct solver = mumps
end
subsection Boundary conditions
  set Roller    = 0
  set Absorbing = 2, 3
  set Traction  = 1
  subsection Traction function
    set Function constants  = p0=1e8, a=6.25e-5, T=1e-7
    set Function expression = 0; -p0 * exp(-(x/a)^2) * sin(pi*t/T)^2
  end
end
subsection Output
  set Directory = run_${level}_${solver}
  set Progress  = false
end
PRM
}

printf "| level | solver | DoFs | cells | setup s | assembly s | prec. setup s | Krylov s | Newton | linear | linear/Newton | peak MB/rank |\n"
printf "|---|---|---|---|---|---|---|---|---|---|---|---|\n"
for level in $levels; do
  for solver in $solvers; do
    write_case "$level" "$solver" "case_${level}_${solver}.prm"
    line=$(mpirun -np "${NP:-2}" "$IMPINGE_BUILD/impinge" "case_${level}_${solver}.prm" 2>&1 \
           | grep "^benchmark:" || true)
    if [ -z "$line" ]; then
      printf "| %s | %s | failed (see %s) |\n" "$level" "$solver" "$work/run_${level}_${solver}"
      continue
    fi
    echo "$line" | /usr/bin/python3 -c "
import sys
f = sys.stdin.read().split()[1:]
d = dict(zip(f[0::2], f[1::2]))
n, l = int(d['newton']), int(d['linear'])
krylov = float(d['solve_s']) - float(d['preconditioner_s'])
print('| $level | $solver | %s | %s | %.2f | %.2f | %.2f | %.2f | %d | %d | %s | %.0f |' % (
  d['dofs'], d['cells'], float(d['setup_s']), float(d['assembly_s']),
  float(d['preconditioner_s']), krylov, n, l,
  ('%.1f' % (l / n)) if '$solver' != 'direct' else '-', float(d['peak_memory_MB'])))"
  done
done
