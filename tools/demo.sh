#!/usr/bin/env bash
# Sets up, builds, and runs peel on a built-in demo scene: writes a picture and a GeoJSON file.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
out=demo-output
mkdir -p "$out"
peel=build/bin/peel
"$peel" generate mixed --points 20000 --outliers 0.02 --seed 2026 -o "$out/demo" -q
"$peel" reconstruct "$out/demo.xy" -o "$out/demo.svg" -q
"$peel" reconstruct "$out/demo.xy" -o "$out/demo.geojson" --report "$out/demo-report.json"
echo "demo: picture  $(pwd)/$out/demo.svg"
echo "demo: GeoJSON  $(pwd)/$out/demo.geojson"
echo "demo: report   $(pwd)/$out/demo-report.json"
