#!/usr/bin/env python3
"""Batch benchmark: `peel batch` against a shell loop of `peel reconstruct`, side by side.

Two workloads of generated mixed scenes (5 % outliers) as NPY: many small inputs (1000 of 10^4
points) and a few large ones (10 of 10^6). Each runs as one `peel batch` (the cores shared between
the inputs and the engine's threads) and as a shell loop running `peel reconstruct` per input
(each on all cores), both to .geojson; the outputs are compared byte for byte. --repeat runs each
and keeps the median wall time. Writes bench/results/batch.{csv,md,svg} and refreshes the docs
section between the bench:batch markers (docs/performance.md).

usage: python3 bench/batch.py [--small N] [--large N] [--repeat R] [--peel PATH]
"""

import argparse
import filecmp
import os
import pathlib
import shlex
import statistics
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from benchlib import machine_line, replace_doc_section, write_rows_csv  # noqa: E402
from svgplot import bar_plot_svg  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"


def inputs(peel, folder, count, points):
    """count NPY scenes of `points` points in folder (seeds 1..count)."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for seed in range(1, count + 1):
        prefix = folder / f"s{seed}"
        if not (folder / f"s{seed}.npy").exists():
            subprocess.run([peel, "generate", "mixed", "--points", str(points), "--outliers", "0.05", "--seed",
                            str(seed), "--npy", "--no-truth", "-q", "-o", str(prefix)], check=True)
        paths.append(folder / f"s{seed}.npy")
    return paths


def timed(cmd):
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    return time.perf_counter() - t0


def same_outputs(a, b, paths):
    return all(filecmp.cmp(a / f"{p.stem}.geojson", b / f"{p.stem}.geojson", shallow=False) for p in paths)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--small", type=int, default=1000, help="inputs of 10^4 points")
    ap.add_argument("--large", type=int, default=10, help="inputs of 10^6 points")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--peel", default=str(ROOT / "build" / "bin" / "peel"))
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory(prefix="peel-batch-") as tmp:
        tmp = pathlib.Path(tmp)
        for name, count, points in (("small", args.small, 10_000), ("large", args.large, 1_000_000)):
            paths = inputs(args.peel, tmp / name, count, points)
            batch_dir, loop_dir = tmp / f"{name}-batch", tmp / f"{name}-loop"
            loop_dir.mkdir()
            script = tmp / f"{name}-loop.sh"
            script.write_text("set -e\n" + "".join(f"{shlex.quote(args.peel)} reconstruct {shlex.quote(str(p))} -q -o "
                                                   f"{shlex.quote(str(loop_dir / (p.stem + '.geojson')))}\n"
                                                   for p in paths))
            times = {"peel batch": [], "shell loop": []}
            for _ in range(args.repeat):
                subprocess.run(["rm", "-rf", str(batch_dir)], check=True)
                times["peel batch"].append(timed([args.peel, "batch", *map(str, paths), "--out-dir", str(batch_dir),
                                                  "--format", "geojson", "-q"]))
                times["shell loop"].append(timed(["sh", str(script)]))
            identical = same_outputs(batch_dir, loop_dir, paths)
            loop_seconds = statistics.median(times["shell loop"])
            for how, t in times.items():
                seconds = statistics.median(t)
                rows.append({"workload": f"{count} x {points:,} points", "run": how, "seconds": round(seconds, 3),
                             "inputs_per_s": round(count / seconds, 1), "speedup_vs_loop": round(loop_seconds / seconds, 2),
                             "identical": identical})
    RESULTS.mkdir(parents=True, exist_ok=True)
    write_rows_csv(RESULTS / "batch.csv", rows)
    cmd = "python3 bench/batch.py" + ("" if (args.small, args.large, args.repeat) == (1000, 10, 3)
                                      else f" --small {args.small} --large {args.large} --repeat {args.repeat}")
    lines = [machine_line(cmd) + " median wall seconds, outputs .geojson, compared byte for byte.", "",
             "| workload | run | seconds | inputs/s | × shell loop | identical |", "|---|---|---:|---:|---:|---|"]
    lines += [f"| {r['workload']} | {r['run']} | {r['seconds']:.2f} | {r['inputs_per_s']:g} | {r['speedup_vs_loop']:.2f} | "
              f"{'yes' if r['identical'] else 'NO'} |" for r in rows]
    (RESULTS / "batch.md").write_text("\n".join(lines) + "\n")
    bars = [(f"{r['workload']}, {r['run']}", r["seconds"], i // 2) for i, r in enumerate(rows)]
    (RESULTS / "batch.svg").write_text(bar_plot_svg("peel batch against a shell loop", "wall seconds", bars) + "\n")
    replace_doc_section("batch", "\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
