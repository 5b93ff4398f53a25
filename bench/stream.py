#!/usr/bin/env python3
"""Streaming benchmark: NPY input to .edges (and .csv) output on generated mixed scenes (5 % outliers).

For each point count and output format, runs the in-memory path (default options) and the
streaming path (--stream --memory MB) side by side on the same NPY file, compares the
outputs byte for byte, and records wall time, peak RSS, spill bytes and the window counts.
.edges streams the merged edges; .csv the curves assembled and nested out of core. Writes
bench/results/stream.{csv,svg,md} and refreshes the docs section between the
bench:stream markers.

usage: python3 bench/stream.py [--sizes 10000000,100000000] [--formats edges,csv] [--memory 1024]
                               [--in-memory-max N] [--tmp DIR] [--peel PATH]
"""

import argparse
import csv
import filecmp
import json
import os
import pathlib
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # no bench/__pycache__
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from benchlib import machine_line, mixed_npy_scene, replace_doc_section, run_measured  # noqa: E402
from svgplot import line_plot  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"


def run(peel, tmp, n, path, fmt, options):
    """One reconstruct run; returns its result row and output path."""
    source = mixed_npy_scene(peel, tmp, n)
    out = os.path.join(tmp, f"mixed{n}.{path}.{fmt}")
    report = os.path.join(tmp, "report.json")
    wall, rss = run_measured([peel, "reconstruct", source, "-o", out, "--report", report, "-q"] + options)
    with open(report) as f:
        rep = json.load(f)
    row = {"points": n, "path": path, "format": fmt, "wall_s": round(wall, 2), "mpts_per_s": round(n / wall / 1e6, 3),
           "rss_mib": round(rss), "bytes_per_point": round(rss * 2**20 / n, 1)}
    counts = rep["counts"]
    for key in ("blocks", "windows", "regrown_windows", "largest_window"):
        if key in counts:
            row[key] = counts[key]
    if "spill_bytes" in counts:
        row["spill_mib"] = round(counts["spill_bytes"] / 2**20)
    for stage, seconds in rep["seconds"].items():
        if stage != "total":
            row[stage + "_s"] = round(seconds, 2)
    return row, out


def compare(peel, tmp, n, fmt, memory_mb, in_memory_max):
    """The streaming run of one size and format, after the in-memory one when it fits; their rows."""
    stream_row, stream_out = run(peel, tmp, n, "streaming", fmt, ["--stream", "--memory", str(memory_mb)])
    rows = []
    if n <= in_memory_max:
        memory_row, memory_out = run(peel, tmp, n, "in-memory", fmt, [])
        stream_row["identical_to_in_memory"] = filecmp.cmp(memory_out, stream_out, shallow=False)
        stream_row["speed_vs_in_memory"] = round(memory_row["wall_s"] / stream_row["wall_s"], 2)
        rows.append(memory_row)
        os.remove(memory_out)
    os.remove(stream_out)
    return rows + [stream_row]


def sweep(peel, tmp, sizes, formats, memory_mb, in_memory_max):
    rows = []
    for n in sizes:
        for fmt in formats:
            rows += compare(peel, tmp, n, fmt, memory_mb, in_memory_max)
            print(rows[-1], flush=True)
    return rows


def write_outputs(rows, memory_mb):
    RESULTS.mkdir(parents=True, exist_ok=True)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(RESULTS / "stream.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    formats = list(dict.fromkeys(r["format"] for r in rows))
    series = [(f"{path} .{fmt}", [(r["points"], r["wall_s"]) for r in rows if r["path"] == path and r["format"] == fmt])
              for fmt in formats for path in ("in-memory", "streaming")]
    line_plot(RESULTS / "stream.svg", f"NPY in, mixed scene; streaming with --memory {memory_mb}",
              "input points", "wall seconds", series, logx=True, logy=True)
    return markdown(rows)


def markdown(rows):
    lines = ["| points | output | path | wall s | M points/s | peak RSS MiB | bytes/point | spill MiB | blocks | windows "
             "(regrown) | identical |",
             "|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        identical = r.get("identical_to_in_memory")
        lines.append(f"| {r['points']:,} | .{r['format']} | {r['path']} | {r['wall_s']:.2f} | {r['mpts_per_s']:.2f} | "
                     f"{r['rss_mib']:.0f} | {r['bytes_per_point']:.1f} | {r.get('spill_mib', '')} | "
                     f"{r.get('blocks', '')} | {str(r['windows']) + ' (' + str(r['regrown_windows']) + ')' if 'windows' in r else ''} | "
                     f"{'' if identical is None else ('yes' if identical else 'NO')} |")
    streaming = [r for r in rows if r["path"] == "streaming"]
    stages = []
    for r in streaming:
        stages += [k for k in r if k.endswith("_s") and k not in ("wall_s", "mpts_per_s") and k not in stages]
    lines += ["", "Seconds per stage of the streaming runs:", "",
              "| points | output | " + " | ".join(s[:-2] for s in stages) + " |", "|---:|---|" + "---:|" * len(stages)]
    for r in streaming:
        lines.append(f"| {r['points']:,} | .{r['format']} | " +
                     " | ".join(f"{r[s]:.2f}" if s in r else "" for s in stages) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="10000000,100000000")
    ap.add_argument("--formats", default="edges,csv", help="output formats, each run on both paths")
    ap.add_argument("--memory", type=int, default=1024, help="--memory of the streaming runs, MiB")
    ap.add_argument("--in-memory-max", type=int, default=100_000_000,
                    help="largest size also run in memory (needs about 75 bytes a point)")
    ap.add_argument("--tmp", default=None, help="folder for the inputs and outputs (default: a temporary one)")
    ap.add_argument("--peel", default=str(ROOT / "build" / "bin" / "peel"))
    ap.add_argument("--no-readme", action="store_true")
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    with tempfile.TemporaryDirectory(dir=args.tmp) as tmp:
        rows = sweep(args.peel, tmp, sizes, args.formats.split(","), args.memory, args.in_memory_max)
    table = write_outputs(rows, args.memory)
    print(table)
    if not args.no_readme:
        cmd = f"python3 bench/stream.py --sizes {args.sizes} --formats {args.formats} --memory {args.memory}"
        replace_doc_section("stream", machine_line(cmd) + "\n\n" + table)


if __name__ == "__main__":
    main()
