#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) into build-fuzz/ and runs
# each bin/fuzz_* for PEEL_FUZZ_SECONDS seconds (default 60) on a seed corpus
# written by `peel generate`. Fails on the first crash, leak, sanitizer report
# or abort; the input that caused it is left in build-fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup-fuzz.sh
seconds="${PEEL_FUZZ_SECONDS:-60}"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DPEEL_BUILD_FUZZERS=ON -DPEEL_BUILD_TESTS=OFF -DPEEL_BUILD_BENCH=OFF > build-fuzz.log 2>&1 \
  || { cat build-fuzz.log; exit 1; }
cmake --build build-fuzz -j"$(nproc)" --target peel_fuzzers peel >> build-fuzz.log 2>&1 \
  || { tail -50 build-fuzz.log; exit 1; }

# Small generated scenes, as text point files (the corpus keeps what fuzzing adds).
seeds=build-fuzz/seeds
rm -rf "$seeds" && mkdir -p "$seeds" build-fuzz/artifacts
for scene in circles nested arcs mixed lattice figure8; do
  for n in 40 300; do
    build-fuzz/bin/peel generate "$scene" --points "$n" --seed 7 -q -o "$seeds/$scene-$n"
  done
  build-fuzz/bin/peel generate "$scene" --points 200 --seed 3 --noise 0.5 --outliers 0.1 -q -o "$seeds/$scene-noisy"
done

# Binary seeds: the same few points as NPY, binary PLY and LAS, and a PLY that peel wrote.
binary_seeds=build-fuzz/binary-seeds
rm -rf "$binary_seeds" && mkdir -p "$binary_seeds"
python3 bench/make_read_inputs.py 40 "$binary_seeds" > /dev/null
build-fuzz/bin/peel reconstruct "$seeds/mixed-300.xy" -o "$binary_seeds/peel-output.ply" -q
# An ascii PLY: an element before the vertices, extra and list properties, an element after.
{
  printf 'ply\nformat ascii 1.0\ncomment seed\nelement camera 1\nproperty float px\n'
  printf 'element vertex 40\nproperty double x\nproperty uchar k\nproperty list uchar int ids\nproperty double y\n'
  printf 'element face 1\nproperty list uchar int vertex_indices\nend_header\n2.5\n'
  awk 'NF >= 2 && $1 !~ /^#/ { if (n++ < 40) print $1, 7, "2 1 3", $2 }' "$seeds/mixed-300.xy"
  printf '3 0 1 2\n'
} > "$binary_seeds/ascii.ply"

# Writes the seeds of one fuzzer into its corpus folder.
seed_corpus() {
  local name=$1 corpus=$2 f
  mkdir -p "$corpus"
  case "$name" in
    fuzz_npy_reader) cp "$binary_seeds"/*.npy "$corpus/"; return ;;
    fuzz_las_reader) cp "$binary_seeds"/*.las "$corpus/"; return ;;
    fuzz_ply_reader) cp "$binary_seeds"/*.ply "$corpus/"; return ;;
  esac
  for f in "$seeds"/*; do
    case "$name" in
      # Its first byte 6 selects "the rest is a text point file", the second is unused there.
      fuzz_reconstruct) { printf '\006\000'; cat "$f"; } > "$corpus/seed-$(basename "$f")" ;;
      *) cp "$f" "$corpus/seed-$(basename "$f")" ;;
    esac
  done
}

export ASAN_OPTIONS=abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
for fuzzer in build-fuzz/bin/fuzz_*; do
  name=$(basename "$fuzzer")
  corpus=build-fuzz/corpus/$name
  seed_corpus "$name" "$corpus"
  echo "fuzz: $name for ${seconds}s"
  "$fuzzer" -max_total_time="$seconds" -timeout=60 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/artifacts/$name-" "$corpus" > "build-fuzz/$name.log" 2>&1 \
    || { tail -60 "build-fuzz/$name.log"; echo "fuzz: $name FAILED (input in build-fuzz/artifacts/)"; exit 1; }
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "build-fuzz/$name.log" | sed "s/^/fuzz: $name /"
done
echo "fuzz: ok"
