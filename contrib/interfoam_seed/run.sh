#!/bin/bash
# The seed's droplet impact on the rigid wall with the seed's solver
# (interFoam of Debian's OpenFOAM v1912), uniform cells, on N ranks: the
# reference time that impinge's droplet cases are measured against on the
# same machine (doc/benchmarks.md).
#   contrib/interfoam_seed/run.sh [cell size in m, default 4e-6] [ranks, default 2]
# Works in ./interfoam_seed_<size>; prints the wall time of interFoam alone.
set -e
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
size="${1:-4e-6}"
ranks="${2:-2}"
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
command -v interFoam >/dev/null || {
  echo "interFoam not found: apt-get install openfoam (Debian 12: v1912)" >&2
  exit 1
}
# Debian's OpenFOAM environment; its bashrc reads unset variables.
set +e
source /usr/share/openfoam/etc/bashrc >/dev/null 2>&1
set -e
work="interfoam_seed_$size"
rm -rf "$work"
mkdir -p "$work"
cp -r "$here/system" "$here/constant" "$work/"
cp -r "$here/0.orig" "$work/0"
read -r nr nz xr yr < <(awk -v h="$size" 'BEGIN {
  a = 2.5 * atan2(0, -1) / 180
  printf "%d %d %.9e %.9e\n", 2e-3 / h + 0.5, 1e-3 / h + 0.5, 2e-3 * cos(a), 2e-3 * sin(a) }')
sed -i "s/^nr .*/nr  $nr;/; s/^nz .*/nz  $nz;/; s/^xr .*/xr  $xr;/;
        s/^yr .*/yr  $yr;/; s/^myr .*/myr -$yr;/" "$work/system/blockMeshDict"
sed -i "s/^numberOfSubdomains .*/numberOfSubdomains $ranks;/; s/n (2 1 1)/n ($ranks 1 1)/" \
  "$work/system/decomposeParDict"
cd "$work"
blockMesh > log.blockMesh
setFields > log.setFields
if [ "$ranks" -gt 1 ]; then
  decomposePar > log.decomposePar
  start=$(date +%s.%N)
  mpirun -np "$ranks" interFoam -parallel > log.interFoam
else
  start=$(date +%s.%N)
  interFoam > log.interFoam
fi
end=$(date +%s.%N)
steps=$(grep -c "^Time = " log.interFoam)
cells=$(grep -m1 "nCells:" log.blockMesh | awk '{print $2}')
echo "interFoam: cell size $size m, $cells cells, $ranks ranks, $steps steps," \
  "wall time $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }') s"
