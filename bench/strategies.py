#!/usr/bin/env python3
"""Whole-process wall time of the incremental and the global strategy on the thesis's Table 6.1
pairs of 5 / 10 / 20 objects (Domen_SAT_10blokiranja), with and without `--optimize length`.

The runs alternate (incremental, global, incremental, ...) so that a change in the shared
machine's load falls on both alike; each configuration's median and minimum are printed, with
the plan's length and the exit code of the last run.

  bench/strategies.py --tampc build-rel/src/cli/tampc [--repeat 5] [--timeout 120]
"""
import argparse
import json
import statistics
import subprocess
import time

PAIRS = [(n, "examples/thesis/Domen_SAT_10blokiranja.txt", f"examples/thesis/Scena_SAT_{n}predmeta.txt")
         for n in (5, 10, 20)]
OUTLINES = ["outlines/thesis.tp", "outlines/pack_process_store.tp"]


def once(tampc, words, timeout):
    started = time.perf_counter()
    try:
        r = subprocess.run([tampc] + words, capture_output=True, timeout=timeout + 30)
    except subprocess.TimeoutExpired:
        return time.perf_counter() - started, None, "killed"
    seconds = time.perf_counter() - started
    length = None
    if r.returncode == 0:
        data = json.loads(r.stdout)
        length = f"{data['total_length']}{' proved' if data.get('optimal') else ''}"
    return seconds, length, r.returncode


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--tampc", required=True)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--timeout", type=float, default=120)
    args = parser.parse_args()
    print("| outline | objects | --optimize | incremental median (min) | global median (min) | lengths |")
    print("| --- | --- | --- | --- | --- | --- |")
    for outline in OUTLINES:
        for n, domain, scene in PAIRS:
            for optimize in (False, True):
                base = [outline, "--domain", domain, "--scene", scene, "--max-length", "300", "--emit", "json",
                        "--quiet", "--timeout", str(args.timeout)] + (["--optimize", "length"] if optimize else [])
                times = {"incremental": [], "global": []}
                last = {}
                for _ in range(args.repeat):
                    for strategy in times:
                        seconds, length, code = once(args.tampc, base + ["--strategy", strategy], args.timeout)
                        times[strategy].append(seconds)
                        last[strategy] = f"{length} (exit {code})"
                cells = [f"{statistics.median(t):.2f} ({min(t):.2f}) s" for t in times.values()]
                print(f"| {outline.split('/')[-1]} | {n} | {'yes' if optimize else 'no'} | {cells[0]} | {cells[1]} | "
                      f"{last['incremental']} / {last['global']} |", flush=True)


if __name__ == "__main__":
    main()
