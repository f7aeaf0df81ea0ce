#!/bin/bash
# Shared set-up of contrib/run.sh and contrib/test.sh: install the Debian 12
# packages impinge needs (only those missing, quietly), then configure and
# build in Release. Sourced, not run.

IMPINGE_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
IMPINGE_BUILD="${IMPINGE_BUILD:-$IMPINGE_ROOT/build}"
IMPINGE_JOBS="${IMPINGE_JOBS:-2}"

impinge_install_packages()
{
  local packages="libdeal.ii-dev numdiff cmake g++ make openmpi-bin python3-matplotlib"
  local missing=""
  for p in $packages; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
      || missing="$missing $p"
  done
  [ -z "$missing" ] && return 0
  echo "impinge: installing$missing"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq >/dev/null || return 1
  $sudo apt-get install -y -qq --no-install-recommends $missing >/dev/null || return 1
}

impinge_build()
{
  mkdir -p "$IMPINGE_BUILD" || return 1
  cmake -S "$IMPINGE_ROOT" -B "$IMPINGE_BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null \
    || return 1
  local log="$IMPINGE_BUILD/build.log"
  if ! cmake --build "$IMPINGE_BUILD" -- -j"$IMPINGE_JOBS" >"$log" 2>&1; then
    grep -E -A5 "error" "$log" | head -60
    echo "impinge: the build failed; see $log" >&2
    return 1
  fi
  echo "impinge: built $IMPINGE_BUILD/impinge"
}

# Copy prm/CASE.prm to NAME.prm for a benchmark run: output into the folder
# NAME, no summary file, no profiles, no VTU; with LEVEL, the case's maximum
# refinement level and the level of its refinement region (the droplet case
# files' one region, whose line ends with its level).
# Usage: impinge_benchmark_prm CASE NAME [LEVEL]
impinge_benchmark_prm()
{
  local case_name="$1" name="$2" level="$3"
  sed -e "s#output/$case_name/summary.txt##" \
      -e "s#output/$case_name#$name#" \
      -e "s/set Profile times  = .*/set Profile times  =/" \
      -e "s/set Time interval  = .*/set Time interval  = 0/" \
      "$IMPINGE_ROOT/prm/$case_name.prm" > "$name.prm" || return 1
  [ -z "$level" ] && return 0
  sed -i -e "s/set Maximum level\( *\)= .*/set Maximum level\1= $level/" \
      -e "s/\(31.25e-6, \)[0-9]*$/\1$level/" "$name.prm"
}

# Open MPI refuses to start as root unless told.
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1
  export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
