#!/usr/bin/env python3
"""Scaling benchmark: text input to edges output on generated mixed scenes (5 % outliers).

Sweeps the point count (global path on 1 thread, tiled path on 1..N threads, doubling),
then the tile size at the largest count. Every tiled run's output is compared byte for
byte with the global run of the same input. Writes bench/results/scaling.{csv,svg,md}
and refreshes the docs section between the bench:scaling markers.

usage: python3 bench/scaling.py [--max-points N] [--threads 1:N:*2] [--repeat R] [--peel PATH]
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
from benchlib import machine_line, replace_doc_section, run_measured  # noqa: E402
from svgplot import line_plot  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"


def thread_counts(spec):
    """'1:N:*2' -> [1, 2, 4, ..., N] (N included)."""
    lo, hi, step = spec.split(":")
    lo, hi, factor = int(lo), int(hi), int(step.lstrip("*"))
    out, t = [], lo
    while t < hi:
        out.append(t)
        t *= factor
    return out + [hi]


def sizes_up_to(n):
    out, s = [], 10_000
    while s < n:
        out.append(s)
        s *= 4
    if n > 1_000_000:
        out.append(1_000_000)  # the figure the README quotes
    return sorted(set(out + [n]))


class Bench:
    def __init__(self, peel, tmp, repeat):
        self.peel, self.tmp, self.repeat = peel, tmp, repeat

    def scene(self, n):
        prefix = os.path.join(self.tmp, f"mixed{n}")
        if not os.path.exists(prefix + ".xy"):
            subprocess.run([self.peel, "generate", "mixed", "--points", str(n), "--outliers", "0.05",
                            "--seed", "1", "-o", prefix, "-q"], check=True)
        return prefix

    def run(self, n, label, options):
        """Best of `repeat` runs; returns a result row."""
        prefix = self.scene(n)
        out = f"{prefix}.{label}.edges"
        best = None
        for _ in range(self.repeat):
            report = os.path.join(self.tmp, "report.json")
            wall, rss = run_measured([self.peel, "reconstruct", prefix + ".xy", "-o", out, "--report", report, "-q"]
                                     + options)
            rep = json.load(open(report))
            if best is None or wall < best["wall_s"]:
                best = {"points": n, "path": label, "wall_s": round(wall, 4), "rss_mib": round(rss, 1),
                        "tiles": rep["counts"]["tiles"],
                        "triangulated_points": rep["counts"]["triangulated_points"],
                        **{f"{k}_s": round(v, 4) for k, v in rep["seconds"].items()}}
        best["mpts_per_s"] = round(n / best["wall_s"] / 1e6, 3)
        best["bytes_per_point"] = round(best["rss_mib"] * 2**20 / n, 1)
        best["identical_to_global"] = filecmp.cmp(out, f"{prefix}.global.edges", shallow=False) \
            if label != "global" else True
        return best


def sweep(bench, sizes, threads, tile_sizes):
    rows = []
    for n in sizes:
        g = bench.run(n, "global", ["--tiles", "1", "--threads", "1"])
        rows.append(g)
        one_thread = None
        for t in threads:
            r = bench.run(n, f"tiled-t{t}", ["--threads", str(t)])
            r["threads"] = t
            one_thread = one_thread or r["wall_s"]
            r["speedup_vs_global"] = round(g["wall_s"] / r["wall_s"], 2)
            r["parallel_efficiency"] = round(one_thread / r["wall_s"] / t, 2)
            rows.append(r)
        print(f"{n:>10} points: global {g['wall_s']:.2f} s; " +
              ", ".join(f"{r['threads']}T {r['wall_s']:.2f} s" for r in rows if r["points"] == n and "threads" in r),
              flush=True)
    n = sizes[-1]
    g = next(r for r in rows if r["points"] == n and r["path"] == "global")
    for tp in tile_sizes:
        r = bench.run(n, f"tiled-tp{tp}", ["--threads", str(threads[-1]), "--tile-points", str(tp)])
        r["threads"], r["tile_points"] = threads[-1], tp
        r["speedup_vs_global"] = round(g["wall_s"] / r["wall_s"], 2)
        rows.append(r)
    return rows


def write_outputs(rows, threads):
    RESULTS.mkdir(parents=True, exist_ok=True)
    keys = sorted({k for r in rows for k in r}, key=lambda k: list(rows[0].keys()).index(k) if k in rows[0] else 99)
    with open(RESULTS / "scaling.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    size_rows = [r for r in rows if "tile_points" not in r]
    series = [("global, 1 thread", [(r["points"], r["mpts_per_s"]) for r in size_rows if r["path"] == "global"])]
    for t in threads:
        series.append((f"tiled, {t} thread{'s' if t > 1 else ''}",
                       [(r["points"], r["mpts_per_s"]) for r in size_rows if r.get("threads") == t]))
    line_plot(RESULTS / "scaling.svg", "peel end to end (text in, edges out), mixed scene, 5 % outliers",
              "input points", "million points per second", series, logx=True)
    return markdown(rows)


def markdown(rows):
    lines = ["| points | path | threads | tile points | wall s | M points/s | speedup vs global | efficiency | "
             "peak RSS MiB | bytes/point | identical |",
             "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        lines.append(f"| {r['points']:,} | {'global' if r['path'] == 'global' else 'tiled'} | {r.get('threads', 1)} | "
                     f"{r.get('tile_points', 8192 if r['path'] != 'global' else '')} | {r['wall_s']:.2f} | "
                     f"{r['mpts_per_s']:.2f} | {r.get('speedup_vs_global', '')} | {r.get('parallel_efficiency', '')} | "
                     f"{r['rss_mib']:.0f} | {r['bytes_per_point']:.0f} | {'yes' if r['identical_to_global'] else 'NO'} |")
    stage_rows = [r for r in rows if r["points"] == max(x["points"] for x in rows) and "tile_points" not in r]
    stages = []
    for r in stage_rows:
        stages += [k for k in r if k.endswith("_s") and k not in ("wall_s", "total_s", "mpts_per_s") and k not in stages]
    lines += ["", f"Seconds per stage at {stage_rows[-1]['points']:,} points:", "",
              "| path | " + " | ".join(s[:-2] for s in stages) + " |", "|---|" + "---:|" * len(stages)]
    for r in stage_rows:
        lines.append(f"| {r['path']} | " + " | ".join(f"{r.get(s, 0):.2f}" for s in stages) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max-points", type=int, default=4_000_000)
    ap.add_argument("--threads", default=f"1:{os.cpu_count()}:*2")
    ap.add_argument("--tile-sizes", default="2048,8192,32768")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--peel", default=str(ROOT / "build" / "bin" / "peel"))
    args = ap.parse_args()
    threads = thread_counts(args.threads)
    with tempfile.TemporaryDirectory() as tmp:
        rows = sweep(Bench(args.peel, tmp, args.repeat), sizes_up_to(args.max_points), threads,
                     [int(t) for t in args.tile_sizes.split(",")])
    table = write_outputs(rows, threads)
    print(table)
    cmd = f"python3 bench/scaling.py --max-points {args.max_points} --threads {args.threads} --repeat {args.repeat}"
    line = machine_line(cmd).rstrip(":") + f", each row the best of {args.repeat} runs:"
    replace_doc_section("scaling", line + "\n\n" + table)


if __name__ == "__main__":
    main()
