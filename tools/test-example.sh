#!/usr/bin/env bash
# Installs the built peel into a scratch prefix and builds and runs
# examples/cpp against that installed package (find_package(peel)), then runs
# examples/python against the built module. Needs tools/build.sh first.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=$(mktemp -d /tmp/peel-install.XXXXXX)
trap 'rm -rf "$prefix"' EXIT
cmake --install build --prefix "$prefix" > "$prefix/install.log"
cmake -S examples/cpp -B "$prefix/example" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" > "$prefix/configure.log" ||
  { cat "$prefix/configure.log"; exit 1; }
cmake --build "$prefix/example" -j"$(nproc)" > "$prefix/build.log" || { cat "$prefix/build.log"; exit 1; }
"$prefix/example/rings" "$prefix/rings.geojson"
if ls build/python/peel*.so > /dev/null 2>&1; then
  PYTHONPATH=build/python /usr/bin/python3 examples/python/rings.py
else
  echo "example: build/python has no peel module (built without Python); examples/python skipped"
fi
echo "example: ok"
