#!/usr/bin/env bash
# Installs peel's build dependencies from Debian 12 packages. Safe to re-run.
set -euo pipefail

packages=(build-essential cmake libcgal-dev libgmp-dev libmpfr-dev libtbb-dev libflann-dev liblz4-dev
          catch2 libfast-float-dev python3
          libpng-dev  # .png pictures (the tests read them back with GDAL's PNG driver)
          libopenmpi-dev openmpi-bin  # peel-mpi, the streaming path across MPI ranks
          libgdal-dev gdal-bin  # GIS outputs through GDAL; the tests read them back with ogr2ogr and ogrinfo
          python3-dev pybind11-dev python3-numpy python3-pytest  # the Python module and its tests
          python3-shapely  # examples/python checks its polygon with shapely
          python3-open3d)  # the tests read peel's .ply with Open3D, a reader that is not ours

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all dependencies present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
