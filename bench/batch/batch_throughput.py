#!/usr/bin/env python3
"""@brief Batch throughput on this machine: items per hour with --jobs 1 and --jobs 2, and the batch machinery's
overhead per item, against a reference in the same run (the same pomeseg-cli commands run one after another by this
script, without the batch).

Usage: bench/batch/batch_throughput.py POMESEG_CLI WORK_DIR [--items N] [--kind simulated|session] [--views V]

Items: 5-view (or --views) trellis-demo scans with evaluate, seeds 3000 + i; `simulated` runs the active simulated
scan (planning and arm included), `session` scans recorded sessions (simulated first, not timed). Prints one JSON
object: per mode the wall time, items per hour, and per item the overhead (its time outside its steps' processes:
checksums, provenance, publication) as seconds and as a share of the item's time (min, median, max).
"""
import argparse
import json
import pathlib
import shutil
import statistics
import subprocess
import sys
import time


def run(args, cwd=None):
    subprocess.run(args, cwd=cwd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("cli")
    parser.add_argument("work")
    parser.add_argument("--items", type=int, default=8)
    parser.add_argument("--kind", choices=["simulated", "session"], default="simulated")
    parser.add_argument("--views", type=int, default=5)
    a = parser.parse_args()
    cli = str(pathlib.Path(a.cli).resolve())
    work = pathlib.Path(a.work).resolve()
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)

    rows = ["id,kind,input,steps,seed,views" if a.kind == "simulated" else "id,kind,input,steps,seed"]
    for i in range(a.items):
        seed = 3000 + i
        if a.kind == "simulated":
            rows.append(f"t{seed},simulated,preset:trellis-demo,scan;evaluate,{seed},{a.views}")
        else:
            run([cli, "simulate", "--preset", "trellis-demo", "--views", str(a.views), "--seed", str(seed), "--out",
                 str(work / "sessions" / f"t{seed}"), "--quiet"])
            rows.append(f"t{seed},session,sessions/t{seed},scan;evaluate,{seed}")
    (work / "manifest.csv").write_text("\n".join(rows) + "\n")

    result = {"items": a.items, "kind": a.kind, "views": a.views, "modes": {}}
    # The reference: the same commands, one after another, each in its own folder (what the batch runs per item).
    start = time.monotonic()
    run([cli, "batch", "run", str(work / "manifest.csv"), "--out", str(work / "plan"), "--jobs", "1", "--quiet"])
    plan_seconds = time.monotonic() - start
    commands = []
    for item in sorted((work / "plan" / "items").iterdir()):
        if item.name.startswith("."):
            continue
        record = json.loads((item / "provenance.json").read_text())
        commands.append((item.name, record["commands"], item / "config.json"))
    start = time.monotonic()
    for name, item_commands, config in commands:
        folder = work / "reference" / name
        folder.mkdir(parents=True)
        shutil.copy(config, folder / "config.json")
        for args in item_commands:
            with open(folder / "out.txt", "ab") as out:
                subprocess.run([cli] + args, cwd=folder, check=True, stdout=out, stderr=subprocess.DEVNULL)
    reference = time.monotonic() - start
    result["modes"]["reference (the commands in a loop)"] = {"wall_s": reference,
                                                              "items_per_hour": 3600 * a.items / reference}

    for jobs in (1, 2):
        out = work / f"jobs{jobs}"
        start = time.monotonic()
        run([cli, "batch", "run", str(work / "manifest.csv"), "--out", str(out), "--jobs", str(jobs), "--quiet"])
        wall = time.monotonic() - start
        records = [json.loads(p.read_text()) for p in sorted(out.glob("items/*/provenance.json"))]
        overhead = [r["overhead_seconds"] for r in records]
        share = [r["overhead_seconds"] / r["seconds"] for r in records]
        result["modes"][f"batch --jobs {jobs}"] = {
            "wall_s": wall,
            "items_per_hour": 3600 * a.items / wall,
            "item_s": {"min": min(r["seconds"] for r in records), "median": statistics.median(r["seconds"] for r in records),
                       "max": max(r["seconds"] for r in records)},
            "overhead_s": {"min": min(overhead), "median": statistics.median(overhead), "max": max(overhead)},
            "overhead_share": {"min": min(share), "median": statistics.median(share), "max": max(share)},
        }
    # A second run of a finished batch: every item is checked (inputs' checksums) and skipped.
    start = time.monotonic()
    run([cli, "batch", "run", str(work / "manifest.csv"), "--out", str(work / "jobs1"), "--quiet"])
    result["resume_all_done_s"] = time.monotonic() - start
    result["first_plan_run_s"] = plan_seconds
    json.dump(result, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
