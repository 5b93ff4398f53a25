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

With --text the scene is a text file (.xy, split by line-aligned byte ranges) instead, every
rank's reading seconds (split, bounds and count stages of its report) are tabled, and
--before PEEL_MPI runs another peel-mpi build beside each run (the same command); it writes
bench/results/mpi_text.csv and the bench:mpi-text section only.

usage: python3 bench/mpi.py [--sizes 10000000] [--pair-only 100000000] [--ranks 1,2,3,4]
                            [--threads 1,2] [--memory 1024] [--tmp DIR]
       python3 bench/mpi.py --text --sizes 10000000 --ranks 1,2 --threads 1 [--before OLD/peel-mpi]
"""

import argparse
import csv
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
from benchlib import machine_line, mixed_npy_scene, replace_doc_section, run_measured, write_rows_csv  # noqa: E402
from svgplot import line_plot  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"


def peel_row(peel, source, out, n, memory_mb):
    """peel --stream --threads 2: the baseline."""
    report = out + ".json"
    wall, rss = run_measured([peel, "reconstruct", source, "-o", out, "--stream", "--threads", "2",
                              "--memory", str(memory_mb), "--report", report, "-q"])
    return {"points": n, "run": "peel --stream", "ranks": 1, "threads": 2, "wall_s": round(wall, 2),
            "vs_peel": 1.0, "exchange_bytes_per_point": 0.0, "gather_bytes_per_point": 0.0,
            "max_rank_rss_mib": round(rss), "imbalance": 1.0, "fetch_rounds": 0, "identical": True}


# The stages in which a rank reads its share: counting its part's lines (text), the first pass, the counting pass.
READ_STAGES = ("split", "bounds", "count")


def mpi_row(args, source, out, n, ranks, threads, baseline, reference, peel_mpi=None, run="peel-mpi"):
    """mpirun -np ranks peel-mpi --threads threads, compared with peel's output."""
    report = out + ".json"
    wall, _ = run_measured([args.mpirun, "--oversubscribe", "-np", str(ranks), peel_mpi or args.peel_mpi, "reconstruct", source,
                            "-o", out, "--threads", str(threads), "--memory", str(args.memory), "--report", report,
                            "-q", "--tmp", os.path.dirname(out)])
    with open(report) as f:
        rep = json.load(f)
    every = rep["ranks"]
    exchanged = sum(r["bytes_sent"] - r["gather_bytes"] for r in every)
    gathered = sum(r["gather_bytes"] for r in every if r["rank"] != 0)
    row = {"points": n, "run": run, "ranks": ranks, "threads": threads, "wall_s": round(wall, 2),
           "vs_peel": round(wall / baseline, 2), "exchange_bytes_per_point": round(exchanged / n, 2),
           "gather_bytes_per_point": round(gathered / n, 2),
           "max_rank_rss_mib": round(max(r["peak_rss_kb"] for r in every) / 1024),
           "imbalance": round(rep["imbalance"], 3), "fetch_rounds": max(r["fetch_rounds"] for r in every),
           "identical": filecmp.cmp(reference, out, shallow=False)}
    for r in every:
        row[f"rank{r['rank']}_rss_mib"] = round(r["peak_rss_kb"] / 1024)
        row[f"rank{r['rank']}_read_seconds"] = round(sum(r["seconds"].get(k, 0.0) for k in READ_STAGES), 2)
    first = next(r for r in every if r["rank"] == 0)
    row["rank0_block_points"] = first["block_points"]
    for stage, seconds in rep["seconds"].items():
        if stage != "total":
            row[stage + "_s"] = round(seconds, 2)
    os.remove(out)
    return row


def sweep(args, tmp, n, ranks_list, threads_list):
    """The rows of one size."""
    source = mixed_text_scene(args.peel, tmp, n) if args.text else mixed_npy_scene(args.peel, tmp, n)
    reference = os.path.join(tmp, f"peel{n}.edges")
    base = peel_row(args.peel, source, reference, n, args.memory)
    print(base, flush=True)
    rows = [base]
    for ranks in ranks_list:
        for threads in threads_list:
            if args.before:
                rows.append(mpi_row(args, source, os.path.join(tmp, f"mpi{n}.edges"), n, ranks, threads, base["wall_s"],
                                    reference, args.before, "peel-mpi before"))
                print(rows[-1], flush=True)
            rows.append(mpi_row(args, source, os.path.join(tmp, f"mpi{n}.edges"), n, ranks, threads, base["wall_s"],
                                reference))
            print(rows[-1], flush=True)
    os.remove(reference)
    os.remove(source)
    return rows


def mixed_text_scene(peel, tmp, n):
    """The text file (.xy) of a generated mixed scene of n points (5 % outliers, seed 1), made once per folder."""
    prefix = os.path.join(tmp, f"mixed{n}")
    if not os.path.exists(prefix + ".xy"):
        subprocess.run([peel, "generate", "mixed", "--points", str(n), "--outliers", "0.05", "--seed", "1",
                        "--no-truth", "-o", prefix, "-q"], check=True)
    return prefix + ".xy"


def reading_table(rows):
    """Every rank's reading seconds (split + bounds + count) of each peel-mpi run."""
    mpi = [r for r in rows if r["run"] != "peel --stream"]
    most = max(r["ranks"] for r in mpi)
    lines = ["", "Seconds each rank spent reading its share (its report's " + " + ".join(READ_STAGES) + " stages):", "",
             "| points | run | ranks x threads | " + " | ".join(f"rank {k}" for k in range(most)) + " |",
             "|---:|---|---|" + "---:|" * most]
    for r in mpi:
        cells = [f"{r[f'rank{k}_read_seconds']:.2f}" if f"rank{k}_read_seconds" in r else "" for k in range(most)]
        lines.append(f"| {r['points']:,} | {r['run']} | {r['ranks']} x {r['threads']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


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
    mpi = [r for r in rows if r["run"] != "peel --stream"]
    stages = []
    for r in mpi:
        stages += [k for k in r if k.endswith("_s") and k != "wall_s" and k not in stages]
    lines += ["", "Rank 0's seconds per stage:", "",
              "| points | run | ranks x threads | " + " | ".join(s[:-2] for s in stages) + " |",
              "|---:|---|---|" + "---:|" * len(stages)]
    for r in mpi:
        lines.append(f"| {r['points']:,} | {r['run']} | {r['ranks']} x {r['threads']} | " +
                     " | ".join(f"{r[s]:.2f}" if s in r else "" for s in stages) + " |")
    return "\n".join(lines)


# The model's assumptions about the cluster (stated in the page it writes).
NODES = 64
MODEL_POINTS = 10**9
CORES_PER_NODE = 32
RANKS_PER_NODE = 4
NETWORK_BYTES_PER_S = 10e9      # per node, each way (100 Gb/s InfiniBand, about 80 % of it)
FILESYSTEM_BYTES_PER_S = 50e9   # the shared file system, all nodes together
INPUT_BYTES_PER_POINT = 16      # NPY float64 x, y
PASSES = 3                      # peel-mpi reads its share three times: bounds, counts, routing


def model(rows):
    """The 64-node model as a calculation from the measured 2 ranks x 1 thread row of the largest size."""
    pair = [r for r in rows if r["run"] == "peel-mpi" and r["ranks"] == 2 and r["threads"] == 1]
    four = [r for r in rows if r["run"] == "peel-mpi" and r["ranks"] == 4]
    if not pair:
        return "(no 2 ranks x 1 thread run measured)"
    m = max(pair, key=lambda r: r["points"])
    n = m["points"]
    per_thread = m["rank0_block_points"] / m["peel_s"]  # points a second one thread peels (rank 0)
    finish = n / (m.get("gather_s", 0) + m.get("merge_s", 0))  # points a second rank 0 finishes
    wide = max(four, key=lambda r: r["points"]) if four else m
    exchanged = wide["exchange_bytes_per_point"]
    gathered = m["gather_bytes_per_point"] * 2  # 2 ranks: half the records reach rank 0 by MPI
    ranks = NODES * RANKS_PER_NODE
    threads = CORES_PER_NODE // RANKS_PER_NODE
    t_read = PASSES * INPUT_BYTES_PER_POINT * MODEL_POINTS / FILESYSTEM_BYTES_PER_S
    # routing: at 4 ranks 3/4 of the points leave their rank; at 256 ranks nearly all do
    route_bytes = exchanged / (3 / 4) * (ranks - 1) / ranks * MODEL_POINTS
    t_route = route_bytes / (NODES * NETWORK_BYTES_PER_S)
    t_peel = MODEL_POINTS / (ranks * threads * per_thread)
    t_gather = max(MODEL_POINTS / finish, gathered * MODEL_POINTS / NETWORK_BYTES_PER_S)
    total = t_read + t_route + t_peel + t_gather
    lines = [
        f"From the {n:,}-point 2 ranks x 1 thread run above: one thread peels {per_thread:,.0f} points/s "
        f"(rank 0's block points over its peel seconds), rank 0 finishes {finish:,.0f} points/s (its gather and "
        f"merge seconds over all points) and {gathered:.2f} bytes a point of block records go to rank 0 (twice "
        f"what rank 1 sent it); from the {wide['points']:,}-point run of {wide['ranks']} ranks, {exchanged:.2f} "
        "bytes a point cross between ranks.",
        "",
        f"Assumptions: {NODES} nodes of {CORES_PER_NODE} cores, {RANKS_PER_NODE} ranks x {threads} threads a node "
        f"({ranks} ranks); peeling scales with threads as measured per thread (no contention: the machine "
        f"measured here is shared, so its per-thread figure is low); {NETWORK_BYTES_PER_S / 1e9:.0f} GB/s a node "
        f"each way; a shared file system of {FILESYSTEM_BYTES_PER_S / 1e9:.0f} GB/s; NPY input "
        f"({INPUT_BYTES_PER_POINT} bytes a point) read {PASSES} times; `.edges` output.",
        "",
        "| stage | calculation | seconds |",
        "|---|---|---:|",
        f"| read | {PASSES} x {INPUT_BYTES_PER_POINT} B x 10^9 / {FILESYSTEM_BYTES_PER_S / 1e9:.0f} GB/s | {t_read:.2f} |",
        f"| route | {exchanged:.2f} / (3/4) x (255/256) B x 10^9 / ({NODES} x {NETWORK_BYTES_PER_S / 1e9:.0f} GB/s) | "
        f"{t_route:.2f} |",
        f"| peel | 10^9 / ({ranks} x {threads} x {per_thread:,.0f}) | {t_peel:.2f} |",
        f"| gather and merge on rank 0 | 10^9 / {finish:,.0f} (its network: {gathered:.2f} B x 10^9 / "
        f"{NETWORK_BYTES_PER_S / 1e9:.0f} GB/s) | {t_gather:.1f} |",
        f"| total | | {total:.1f} |",
        "",
        f"Rank 0's serial finish is {100 * t_gather / total:.0f} % of the total: the ordered gather, not the "
        "peeling, bounds a run this wide. 64 x 10^9 points in one run is out of reach for another reason: ids are "
        "32-bit, so a run holds at most 4.29 x 10^9 points; larger archives run as several regions.",
    ]
    return "\n".join(lines)


def read_rows(path):
    """The rows of a CSV this bench wrote, numbers and booleans as such."""
    def value(text):
        if text in ("True", "False"):
            return text == "True"
        for kind in (int, float):
            try:
                return kind(text)
            except ValueError:
                pass
        return text
    with open(path) as f:
        return [{k: value(v) for k, v in row.items() if v != ""} for row in csv.DictReader(f)]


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
    ap.add_argument("--text", action="store_true", help="a text scene (.xy) instead of NPY; bench/results/mpi_text.csv")
    ap.add_argument("--before", default="", help="with --text: another peel-mpi build run beside each run")
    ap.add_argument("--model-only", action="store_true", help="rewrite only the model, from bench/results/mpi.csv")
    args = ap.parse_args()
    if args.model_only:
        replace_doc_section("mpi-model", model(read_rows(RESULTS / "mpi.csv")))
        return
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
    write_rows_csv(RESULTS / ("mpi_text.csv" if args.text else "mpi.csv"), [{k: r.get(k, "") for k in keys} for r in rows])
    if args.text:
        table = markdown(rows, load_before, load_after) + "\n" + reading_table(rows)
        print(table)
        before = " --before OLD/peel-mpi" if args.before else ""
        cmd = (f"python3 bench/mpi.py --text --sizes {args.sizes} --ranks {args.ranks} --threads {args.threads} "
               f"--memory {args.memory}{before}")
        if not args.no_docs:
            replace_doc_section("mpi-text", machine_line(cmd) + "\n\n" + table)
        return
    sizes = sorted({r["points"] for r in rows})
    threads = sorted({r["threads"] for r in rows if r["run"] == "peel-mpi"})
    series = [(f"{n:,} points, {t} thread{'s' if t > 1 else ''}/rank",
               [(r["ranks"], r["wall_s"]) for r in rows if r["run"] == "peel-mpi" and r["points"] == n and r["threads"] == t])
              for n in sizes for t in threads]
    series = [s for s in series if len(s[1]) > 1]
    if series:
        swept = {n for n in sizes for name, _ in series if name.startswith(f"{n:,} ")}
        hlines = [(f"peel --stream --threads 2, {r['points']:,}", r["wall_s"]) for r in rows
                  if r["run"] == "peel --stream" and r["points"] in swept]
        line_plot(RESULTS / "mpi.svg", f"peel-mpi on one {os.cpu_count()}-core machine, --memory {args.memory}",
                  "ranks", "wall seconds", series, hlines=hlines)
    table = markdown(rows, load_before, load_after)
    print(table)
    if not args.no_docs:
        pair = f" --pair-only {args.pair_only}" if args.pair_only else ""
        cmd = (f"python3 bench/mpi.py --sizes {args.sizes}{pair} --ranks {args.ranks} --threads {args.threads} "
               f"--memory {args.memory}")
        replace_doc_section("mpi", machine_line(cmd) + "\n\n" + table)
        replace_doc_section("mpi-model", model(rows))


if __name__ == "__main__":
    main()
