#!/usr/bin/env python3
"""Global-path throughput: generated mixed scenes from 1e4 to N points, text input to
edges output, time per stage and peak RSS. Writes bench/results/global_path.{csv,svg,md}
and refreshes the README section between the bench:global markers.

usage: python3 bench/global_path.py [--max-points N] [--repeat R] [--peel build/bin/peel]
"""

import argparse
import csv
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from svgplot import line_plot  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"


def run_measured(cmd):
    """Runs cmd; returns (wall seconds, peak RSS in MiB)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{proc.stderr.read().decode()}")
    return wall, usage.ru_maxrss / 1024.0


def sizes_up_to(n):
    out, s = [], 10_000
    while s <= n:
        out.append(s)
        s = s * 4 if s * 4 <= n or s == n else n if s < n else s * 4
    return sorted(set(out))


def bench_one(peel, tmp, n, repeat):
    prefix = os.path.join(tmp, f"mixed{n}")
    subprocess.run([peel, "generate", "mixed", "--points", str(n), "--outliers", "0.05", "--seed", "1",
                    "-o", prefix, "-q"], check=True)
    best = None
    for _ in range(repeat):
        report = os.path.join(tmp, "report.json")
        wall, rss = run_measured([peel, "reconstruct", prefix + ".xy", "-o", prefix + ".out.edges",
                                  "--tiles", "1", "--report", report, "-q"])
        stages = json.load(open(report))["seconds"]
        if best is None or wall < best["wall"]:
            best = {"points": n, "wall": wall, "rss_mib": rss, **stages}
    for ext in (".xy", ".edges", ".out.edges"):
        os.remove(prefix + ext)
    return best


def write_outputs(rows):
    RESULTS.mkdir(parents=True, exist_ok=True)
    keys = list(rows[0].keys())
    with open(RESULTS / "global_path.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    line_plot(RESULTS / "global_path.svg", "peel global path (--tiles 1), 1 thread", "input points",
              "million points per second",
              [("end to end", [(r["points"], r["points"] / r["wall"] / 1e6) for r in rows]),
               ("triangulate+step1", [(r["points"], r["points"] / r["triangulate+step1"] / 1e6) for r in rows])],
              logx=True)
    lines = ["| points | wall s | M points/s | read s | triangulate+step1 s | step2 s | curves s | write s | peak RSS MiB | bytes/point |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['points']:,} | {r['wall']:.2f} | {r['points'] / r['wall'] / 1e6:.2f} | {r['read']:.2f} | "
                     f"{r['triangulate+step1']:.2f} | {r['step2']:.2f} | {r['curves']:.2f} | {r['write']:.2f} | "
                     f"{r['rss_mib']:.0f} | {r['rss_mib'] * 2**20 / r['points']:.0f} |")
    table = "\n".join(lines)
    (RESULTS / "global_path.md").write_text(table + "\n")
    return table


def refresh_readme(table, cmd):
    readme = ROOT / "README.md"
    text = readme.read_text()
    begin, end = "<!-- bench:global -->", "<!-- /bench:global -->"
    if begin not in text:
        return
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    body = f"\n`{cmd}` on this machine ({os.cpu_count()} cores), mixed scene with 5 % outliers:\n\n{table}\n\n"
    readme.write_text(head + begin + body + end + tail)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max-points", type=int, default=4_000_000)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--peel", default=str(ROOT / "build" / "bin" / "peel"))
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        rows = [bench_one(args.peel, tmp, n, args.repeat) for n in sizes_up_to(args.max_points)]
    for r in rows:
        print(f"{r['points']:>10} points  {r['wall']:7.2f} s  {r['points'] / r['wall'] / 1e6:5.2f} M/s  {r['rss_mib']:7.0f} MiB")
    refresh_readme(write_outputs(rows), "python3 bench/global_path.py --max-points %d" % args.max_points)


if __name__ == "__main__":
    main()
