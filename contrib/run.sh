#!/bin/bash
# Usage: contrib/run.sh [case.prm]
# Installs what is missing, builds impinge (Release) and runs the case
# (default: the main case, the seed drop on a two-way coupled Ti-6Al-4V
# substrate) on NP MPI ranks (default 2) from the current
# directory; results go to the case's <Output/Directory>.
set -e
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
case_file="${1:-$IMPINGE_ROOT/prm/droplet_impact_two_way.prm}"
[ -f "$case_file" ] || { echo "contrib/run.sh: no such file: $case_file" >&2; exit 1; }
impinge_install_packages
impinge_build
exec mpirun -np "${NP:-2}" "$IMPINGE_BUILD/impinge" "$case_file"
