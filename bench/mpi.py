#!/usr/bin/env python3
"""peel-mpi benchmark: ranks x threads on one machine against `peel --stream --threads 2`.

For each point count (a generated mixed scene, 5 % outliers, NPY), runs `peel reconstruct
--stream --threads 2` and then `mpirun -np R peel-mpi reconstruct --threads T` for every R and T
(ranks beyond the cores are oversubscribed), all with the same --memory, to .edges. Checks the
bytes against peel's, and records wall time, the bytes exchanged between ranks per input point
(routing and fetches; the block records gathered to rank 0 apart), every rank's peak RSS, the
imbalance (largest over mean block points of a rank) and the fetch rounds. Sizes in --pair-only
run only peel and 2 ranks x 1 thread (the issue's 1.3x target). Writes
bench/results/mpi.{csv,svg} and the docs section between the bench:mpi markers, with the
load average before and after (the machine is shared).

usage: python3 bench/mpi.py [--sizes 10000000] [--pair-only 100000000] [--ranks 1,2,3,4]
                            [--threads 1,2] [--memory 1024] [--tmp DIR]
"""

import argparse
import filecmp
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # no bench/__pycache__
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from benchlib import machine_line, replace_doc_section, run_measured, write_rows_csv  # noqa: E402
from svgplot import line_plot  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"


def scene(peel, tmp, n):
    """The NPY file of a generated mixed scene of n points."""
    prefix = os.path.join(tmp, f"mixed{n}")
    if not os.path.exists(prefix + ".npy"):
        subprocess.run([peel, "generate", "mixed", "--points", str(n), "--outliers", "0.05", "--seed", "1",
                        "--npy", "--no-truth", "-o", prefix, "-q"], check=True)
    return prefix + ".npy"


def peel_row(peel, source, out, n, memory_mb):
    """peel --stream --threads 2: the baseline."""
    report = out + ".json"
    wall, rss = run_measured([peel, "reconstruct", source, "-o", out, "--stream", "--threads", "2",
                              "--memory", str(memory_mb), "--report", report, "-q"])
    return {"points": n, "run": "peel --stream", "ranks": 1, "threads": 2, "wall_s": round(wall, 2),
            "vs_peel": 1.0, "exchange_bytes_per_point": 0.0, "gather_bytes_per_point": 0.0,
            "max_rank_rss_mib": round(rss), "imbalance": 1.0, "fetch_rounds": 0, "identical": True}


def mpi_row(args, source, out, n, ranks, threads, baseline, reference):
    """mpirun -np ranks peel-mpi --threads threads, compared with peel's output."""
    report = out + ".json"
    wall, _ = run_measured([args.mpirun, "--oversubscribe", "-np", str(ranks), args.peel_mpi, "reconstruct", source,
                            "-o", out, "--threads", str(threads), "--memory", str(args.memory), "--report", report,
                            "-q", "--tmp", os.path.dirname(out)])
    with open(report) as f:
        rep = json.load(f)
    every = rep["ranks"]
    exchanged = sum(r["bytes_sent"] - r["gather_bytes"] for r in every)
    gathered = sum(r["gather_bytes"] for r in every if r["rank"] != 0)
    row = {"points": n, "run": "peel-mpi", "ranks": ranks, "threads": threads, "wall_s": round(wall, 2),
           "vs_peel": round(wall / baseline, 2), "exchange_bytes_per_point": round(exchanged / n, 2),
           "gather_bytes_per_point": round(gathered / n, 2),
           "max_rank_rss_mib": round(max(r["peak_rss_kb"] for r in every) / 1024),
           "imbalance": round(rep["imbalance"], 3), "fetch_rounds": max(r["fetch_rounds"] for r in every),
           "identical": filecmp.cmp(reference, out, shallow=False)}
    for r in every:
        row[f"rank{r['rank']}_rss_mib"] = round(r["peak_rss_kb"] / 1024)
    for stage, seconds in rep["seconds"].items():
        if stage != "total":
            row[stage + "_s"] = round(seconds, 2)
    os.remove(out)
    return row


def sweep(args, tmp, n, ranks_list, threads_list):
    """The rows of one size."""
    source = scene(args.peel, tmp, n)
    reference = os.path.join(tmp, f"peel{n}.edges")
    base = peel_row(args.peel, source, reference, n, args.memory)
    print(base, flush=True)
    rows = [base]
    for ranks in ranks_list:
        for threads in threads_list:
            rows.append(mpi_row(args, source, os.path.join(tmp, f"mpi{n}.edges"), n, ranks, threads, base["wall_s"],
                                reference))
            print(rows[-1], flush=True)
    os.remove(reference)
    os.remove(source)
    return rows


def markdown(rows, load_before, load_after):
    lines = [f"Load average (1, 5, 15 min) before: {load_before}, after: {load_after}.", "",
             "| points | run | ranks x threads | wall s | vs peel | exchanged B/point | gathered B/point | "
             "max rank RSS MiB | imbalance | fetch rounds | identical |",
             "|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        lines.append(f"| {r['points']:,} | {r['run']} | {r['ranks']} x {r['threads']} | {r['wall_s']:.2f} | "
                     f"{r['vs_peel']:.2f} | {r['exchange_bytes_per_point']:.2f} | {r['gather_bytes_per_point']:.2f} | "
                     f"{r['max_rank_rss_mib']} | {r['imbalance']:.3f} | {r['fetch_rounds']} | "
                     f"{'yes' if r['identical'] else 'NO'} |")
    mpi = [r for r in rows if r["run"] == "peel-mpi"]
    stages = []
    for r in mpi:
        stages += [k for k in r if k.endswith("_s") and k != "wall_s" and k not in stages]
    lines += ["", "Rank 0's seconds per stage:", "",
              "| points | ranks x threads | " + " | ".join(s[:-2] for s in stages) + " |",
              "|---:|---|" + "---:|" * len(stages)]
    for r in mpi:
        lines.append(f"| {r['points']:,} | {r['ranks']} x {r['threads']} | " +
                     " | ".join(f"{r[s]:.2f}" if s in r else "" for s in stages) + " |")
    return "\n".join(lines)


def load():
    return ", ".join(f"{x:.1f}" for x in os.getloadavg())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="10000000")
    ap.add_argument("--pair-only", default="", help="sizes run only as peel and 2 ranks x 1 thread")
    ap.add_argument("--ranks", default="1,2,3,4")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--memory", type=int, default=1024, help="--memory of every run (per rank), MiB")
    ap.add_argument("--tmp", default=None, help="folder for the inputs and outputs (default: a temporary one)")
    ap.add_argument("--peel", default=str(ROOT / "build" / "bin" / "peel"))
    ap.add_argument("--peel-mpi", default=str(ROOT / "build" / "bin" / "peel-mpi"))
    ap.add_argument("--mpirun", default=shutil.which("mpirun") or "mpirun")
    ap.add_argument("--no-docs", action="store_true")
    args = ap.parse_args()
    if os.geteuid() == 0:  # Open MPI refuses root unless told
        os.environ.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    load_before = load()
    rows = []
    with tempfile.TemporaryDirectory(dir=args.tmp) as tmp:
        for n in [int(s) for s in args.sizes.split(",") if s]:
            rows += sweep(args, tmp, n, [int(r) for r in args.ranks.split(",")], [int(t) for t in args.threads.split(",")])
        for n in [int(s) for s in args.pair_only.split(",") if s]:
            rows += sweep(args, tmp, n, [2], [1])
    load_after = load()
    RESULTS.mkdir(parents=True, exist_ok=True)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    write_rows_csv(RESULTS / "mpi.csv", [{k: r.get(k, "") for k in keys} for r in rows])
    sizes = sorted({r["points"] for r in rows})
    threads = sorted({r["threads"] for r in rows if r["run"] == "peel-mpi"})
    series = [(f"{n:,} points, {t} thread{'s' if t > 1 else ''}/rank",
               [(r["ranks"], r["wall_s"]) for r in rows if r["run"] == "peel-mpi" and r["points"] == n and r["threads"] == t])
              for n in sizes for t in threads]
    series = [s for s in series if len(s[1]) > 1]
    if series:
        hlines = [(f"peel --stream --threads 2, {r['points']:,}", r["wall_s"]) for r in rows if r["run"] == "peel --stream"]
        line_plot(RESULTS / "mpi.svg", f"peel-mpi on one {os.cpu_count()}-core machine, --memory {args.memory}",
                  "ranks", "wall seconds", series, hlines=hlines)
    table = markdown(rows, load_before, load_after)
    print(table)
    if not args.no_docs:
        pair = f" --pair-only {args.pair_only}" if args.pair_only else ""
        cmd = (f"python3 bench/mpi.py --sizes {args.sizes}{pair} --ranks {args.ranks} --threads {args.threads} "
               f"--memory {args.memory}")
        replace_doc_section("mpi", machine_line(cmd) + "\n\n" + table)


if __name__ == "__main__":
    main()
