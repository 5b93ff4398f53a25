#!/usr/bin/env bash
# peel-mpi against `peel reconstruct --stream` on one generated scene: the
# .edges and .geojson bytes for 1, 2, 3 and 4 ranks; for the scene "formats"
# every other format the streaming path writes, on 1 and 3 ranks (docs/mpi.md).
# usage: compare.sh PEEL PEEL_MPI MPIEXEC WORKDIR SCENE
set -euo pipefail
peel=$1 peel_mpi=$2 mpiexec=$3 work=$4/$5 scene=$5
rm -rf "$work" && mkdir -p "$work" && cd "$work"

# Writes the scene's inputs and prints them, with the options the runs share.
make_scene() {
    case $scene in
    outliers)  # noise and outliers: far points, regrown windows reaching other ranks' blocks
        "$peel" generate mixed -o s --points 16000 --seed 5 --noise 0.3 --outliers 0.05 --npy --no-truth -q
        echo "s.npy --block-points 300" ;;
    lattice)  # a grid: cocircular points, points on cell and block borders
        "$peel" generate lattice -o s --points 12000 --seed 2 --npy --no-truth -q
        echo "s.npy --block-points 250" ;;
    duplicates)  # every point twice, in two files: duplicates across ranks, ids continuing across files
        "$peel" generate circles -o s --points 8000 --seed 7 --npy --no-truth -q
        echo "s.npy s.npy --block-points 300" ;;
    collinear)  # collinear runs on integer coordinates (on block borders) and a curve, as text
        { seq 0 1999 | awk '{ printf "%d 0\n%d 40\n", $1, $1 }'
          seq 0 399 | awk '{ printf "0 %d\n", $1 / 10 }'; } > runs.xy
        "$peel" generate nested -o s --points 6000 --seed 3 --no-truth -q
        echo "runs.xy s.xy --block-points 400" ;;
    files)  # several files, NPY and text mixed: ids continue across record ranges and byte ranges
        "$peel" generate arcs -o a --points 5000 --seed 11 --npy --no-truth -q
        "$peel" generate figure8 -o b --points 5000 --seed 12 --no-truth -q
        "$peel" generate mixed -o c --points 5000 --seed 13 --outliers 0.02 --npy --no-truth -q
        echo "a.npy b.xy c.npy --block-points 350" ;;
    formats)  # a binary PLY input (peel's own .ply: read by record range, its edges after the points)
        "$peel" generate mixed -o s --points 8000 --seed 9 --outliers 0.03 --npy --no-truth -q
        "$peel" reconstruct s.npy -o s.ply --stream -q
        echo "s.ply --block-points 300" ;;
    text)  # text split by line-aligned byte ranges: a header, comments, blank lines, CRLF and CR breaks, no last break
        "$peel" generate mixed -o g --points 9000 --seed 14 --outliers 0.03 --no-truth -q
        awk 'BEGIN { printf "# generated\r\n\n x , y # the header\n" }
             { end = NR % 5 ? "\n" : "\r\n"; if (NR % 17 == 0) end = "\r"
               printf "%s, %s%s%s", $1, $2, NR % 7 ? "" : " # note", end
               if (NR % 13 == 0) printf "\n   \n# between\n" }' g.xy > s.csv
        printf '500.25, 500.5' >> s.csv  # the last line without a line break
        echo "s.csv --block-points 300" ;;
    ply_ascii)  # NPY, ascii PLY (byte ranges of its body; a face element after the vertices) and text in one run
        "$peel" generate circles -o a --points 3000 --seed 15 --npy --no-truth -q
        "$peel" generate nested -o b --points 6000 --seed 16 --no-truth -q
        "$peel" generate arcs -o c --points 3000 --seed 17 --no-truth -q
        { printf 'ply\nformat ascii 1.0\ncomment made by compare.sh\nelement vertex %d\n' "$(wc -l < b.xy)"
          printf 'property double x\nproperty double y\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n'
          awk '{ print; if (NR % 11 == 0) print "" }' b.xy
          printf '3 0 1 2\n'; } > b.ply
        echo "a.npy b.ply c.xy --block-points 300" ;;
    tiny)  # files smaller than the ranks: 3 bytes, empty, two CRLF lines, then a scene; every rank's range but one falls in a line
        printf '1 2' > t.xy
        : > e.xy
        printf '3 4\r\n5 6\r\n' > u.xy
        "$peel" generate figure8 -o s --points 4000 --seed 18 --no-truth -q
        echo "t.xy e.xy u.xy s.xy --block-points 300" ;;
    *) echo "unknown scene $scene" >&2; exit 2 ;;
    esac
}

formats="edges geojson" rank_counts="1 2 3 4"
if [ "$scene" = formats ]; then
    formats="obj ply csv wkt geojsonl png" rank_counts="1 3"
fi
read -r -a run_args <<< "$(make_scene)"
for format in $formats; do
    "$peel" reconstruct "${run_args[@]}" --stream --threads 2 -q -o "peel.$format"
    for ranks in $rank_counts; do
        "$mpiexec" --oversubscribe -np "$ranks" "$peel_mpi" reconstruct "${run_args[@]}" --threads 1 -q \
            -o "mpi$ranks.$format" --tmp "$work"
        if ! cmp "peel.$format" "mpi$ranks.$format"; then
            echo "FAIL: $scene .$format with $ranks ranks differs from peel --stream" >&2
            exit 1
        fi
        if [ -n "$(find "$work" -maxdepth 1 -name '.*' -newer "peel.$format" -type f)" ]; then
            echo "FAIL: $scene .$format with $ranks ranks left temporary files" >&2
            exit 1
        fi
    done
    echo "$scene .$format: $rank_counts ranks equal peel --stream ($(wc -c < "peel.$format") bytes)"
done
