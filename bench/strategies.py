#!/usr/bin/env python3
"""Whole-process wall time of the incremental and the global strategy on the thesis's Table 6.1
pairs of 5 / 10 / 20 objects (Domen_SAT_10blokiranja), with and without `--optimize length`.

The runs alternate (incremental, global, incremental, ...) so that a change in the shared
machine's load falls on both alike. Each configuration's CPU time (user + system, of the whole
process) is printed as median and minimum, and the median wall time beside it: on a shared,
overloaded machine the wall time is mostly waiting for a core. With the plan's length and the
exit code of the last run.

  bench/strategies.py --tampc build-rel/src/cli/tampc [--repeat 5] [--timeout 120]
"""
import argparse
import json
import resource
import statistics
import subprocess
import time

PAIRS = [(n, "examples/thesis/Domen_SAT_10blokiranja.txt", f"examples/thesis/Scena_SAT_{n}predmeta.txt")
         for n in (5, 10, 20)]
OUTLINES = ["outlines/thesis.tp", "outlines/pack_process_store.tp"]


def cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def once(tampc, words, timeout):
    """CPU seconds (user + system) of the process, wall seconds, length, exit code."""
    started, started_cpu = time.perf_counter(), cpu()
    try:
        r = subprocess.run([tampc] + words, capture_output=True, timeout=timeout + 30)
    except subprocess.TimeoutExpired:
        return None, time.perf_counter() - started, None, "killed"
    seconds = cpu() - started_cpu
    wall = time.perf_counter() - started
    length = None
    if r.returncode == 0:
        data = json.loads(r.stdout)
        length = f"{data['total_length']}{' proved' if data.get('optimal') else ''}"
    return seconds, wall, length, r.returncode


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--tampc", required=True)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--timeout", type=float, default=120)
    args = parser.parse_args()
    print("| outline | objects | --optimize | incremental CPU median (min) | global CPU median (min) | "
          "wall median, incremental / global | lengths (exit) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for outline in OUTLINES:
        for n, domain, scene in PAIRS:
            for optimize in (False, True):
                base = [outline, "--domain", domain, "--scene", scene, "--max-length", "300", "--emit", "json",
                        "--quiet", "--timeout", str(args.timeout)] + (["--optimize", "length"] if optimize else [])
                times = {"incremental": [], "global": []}
                walls = {"incremental": [], "global": []}
                last = {}
                for _ in range(args.repeat):
                    for strategy in times:
                        seconds, wall, length, code = once(args.tampc, base + ["--strategy", strategy], args.timeout)
                        if seconds is not None:
                            times[strategy].append(seconds)
                        walls[strategy].append(wall)
                        last[strategy] = f"{length} ({code})"
                cells = [f"{statistics.median(t):.2f} ({min(t):.2f}) s" if t else "killed" for t in times.values()]
                wall = " / ".join(f"{statistics.median(w):.1f}" for w in walls.values())
                print(f"| {outline.split('/')[-1]} | {n} | {'yes' if optimize else 'no'} | {cells[0]} | {cells[1]} | "
                      f"{wall} s | {last['incremental']} / {last['global']} |", flush=True)


if __name__ == "__main__":
    main()
