#!/usr/bin/env python3
"""Times `tampc` on every thesis Table 6.1 pair, the unsat cases and generated large worlds
(not a test; bench/README.md says how to read it).

usage: bench/bench.py [--tampc BUILD/src/cli/tampc] [--configs DIR] [--outline FILE] [--runs N]
                      [--timeout SEC] [--generated N ...] [--work DIR]

Prints one row per case: expected and observed verdict (exit code), total length, the best-of-N
wall time of the whole process and its peak resident memory. The generated worlds
(bench/generate_world.py, 100 and 1000 objects by default) have a plan, so they expect exit 0.
Build with -DCMAKE_BUILD_TYPE=Release first.
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

CASES = (
    [(f"Domen_SAT_{k}blokiranja", f"Scena_SAT_{n}predmeta", 300, 0) for n in (5, 10, 20) for k in (2, 5, 10, 20, 30)]
    + [(f"Domen_SAT_{k}blokiranja", f"Scena_SAT_{n}predmeta", 100, 1 if n > 5 else 0)
       for n in (5, 10, 20) for k in (2, 30)]
    + [
        ("Domen_SAT_primer_iz_rada", "Scena_SAT_primer_iz_rada", 300, 0),
        ("Domen_UNSAT_19mesta", "Scena_SAT_20predmeta", 300, 0),
        ("Domen_UNSAT_19mesta", "Scena_SAT_20predmeta", 100, 1),
        ("Domen_UNSAT_zbog_blokiranja_u_masini", "Scena_UNSAT", 300, 1),
        ("Domen_UNSAT_zbog_nepostojece_putanje", "Scena_UNSAT", 300, 1),
        ("Domen_UNSAT_nema_putanje_do_skladista", "Scena_SAT_20predmeta", 300, 1),
        ("Domen_UNSAT_zbog_preduge_putanje", "Scena_UNSAT", 100, 1),
        ("Domen_UNSAT_zbog_preduge_putanje", "Scena_UNSAT", 300, 0),
    ]
)


GNU_TIME = "/usr/bin/time"


def run_once(cmd, timeout, with_memory):
    """Runs one tampc process; returns (exit code or "t/o", stdout, wall ms, peak RSS in KiB or
    None). The peak comes from GNU time's %M: the rusage of a child forked from this Python
    process would count Python's own pages, which tampc's small runs never exceed. GNU time's own
    start adds a few milliseconds, so runs that are timed go without it."""
    with tempfile.NamedTemporaryFile("r", suffix=".rss") as rss_file:
        wrapped = [GNU_TIME, "-f", "%M", "-o", rss_file.name] + cmd if with_memory else cmd
        start = time.perf_counter()
        # A session of its own, so that a timeout ends tampc too and not only GNU time.
        proc = subprocess.Popen(wrapped, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                                start_new_session=True)
        try:
            out, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            return "t/o", "", (time.perf_counter() - start) * 1000, None
        elapsed = (time.perf_counter() - start) * 1000
        lines = rss_file.read().split()
        rss = int(lines[-1]) if lines and lines[-1].isdigit() else None
        return proc.returncode, out, elapsed, rss


def measure(cmd, runs, timeout):
    """The best wall time of `runs` runs, and the peak memory. GNU time's own start adds a few
    milliseconds, so with several runs the timed ones go without it and one more measures memory;
    a single run (the large worlds, where those milliseconds do not matter) does both."""
    best, code, total, memory = None, None, "", None
    has_time = os.access(GNU_TIME, os.X_OK)
    for _ in range(runs):
        code, out, elapsed, rss = run_once(cmd, timeout, with_memory=has_time and runs == 1)
        m = re.search(r"total length (\d+)", out)
        total = m.group(1) if m else ""
        best = elapsed if best is None else min(best, elapsed)
        memory = rss
        if code == "t/o":
            return code, total, best, "-"
    if has_time and runs > 1:
        memory = run_once(cmd, timeout, with_memory=True)[3]
    return code, total, best, "-" if memory is None else memory


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--tampc", default=os.path.join(ROOT, "build", "src", "cli", "tampc"))
    parser.add_argument("--configs", default=os.path.join(ROOT, "examples", "thesis"))
    parser.add_argument("--outline", default=os.path.join(ROOT, "outlines", "thesis.tp"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=30)
    parser.add_argument("--generated", type=int, nargs="*", default=[100, 1000],
                        help="object counts of generated worlds (none: skip them)")
    parser.add_argument("--generated-timeout", type=float, default=600)
    parser.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "tampc-bench"),
                        help="where the generated worlds are written")
    args = parser.parse_args()
    header = f"{'domain':40} {'scene':22} {'max':>9} {'want':>4} {'got':>4} {'total':>7} {'ms':>9} {'KiB':>8}"
    print(header)
    for domain, scene, max_length, want in CASES:
        cmd = [args.tampc, args.outline, "--domain", os.path.join(args.configs, domain + ".txt"),
               "--scene", os.path.join(args.configs, scene + ".txt"), "--max-length", str(max_length)]
        code, total, best, memory = measure(cmd, args.runs, args.timeout)
        print(f"{domain:40} {scene:22} {max_length:>9} {want:>4} {str(code):>4} {total:>7} {best:9.1f} {memory:>8}",
              flush=True)
    if args.generated:
        os.makedirs(args.work, exist_ok=True)
    for objects in args.generated:
        world = os.path.join(args.work, f"generated_{objects}.tp")
        subprocess.run([sys.executable, os.path.join(ROOT, "bench", "generate_world.py"), "--objects", str(objects),
                        "-o", world], check=True)
        max_length = 10**12  # generated worlds are about time and memory, not the bound
        cmd = [args.tampc, args.outline, "--domain", world, "--scene", world, "--max-length", str(max_length)]
        runs = args.runs if objects <= 100 else 1
        code, total, best, memory = measure(cmd, runs, args.generated_timeout)
        print(f"{'generated_' + str(objects):40} {'(same file)':22} {'10^12':>9} {0:>4} {str(code):>4} {total:>7} "
              f"{best:9.1f} {memory:>8}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
