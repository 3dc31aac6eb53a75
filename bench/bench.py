#!/usr/bin/env python3
"""Times `tampc` on every thesis Table 6.1 pair and the unsat cases (not a test).

usage: bench/bench.py [--tampc BUILD/src/cli/tampc] [--configs DIR] [--runs N] [--timeout SEC]

Prints one row per case: expected and observed verdict (exit code), total length, and the
best-of-N wall time of the whole process. Build with -DCMAKE_BUILD_TYPE=Release first.
"""
import argparse
import os
import re
import subprocess
import sys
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


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--tampc", default=os.path.join(ROOT, "build", "src", "cli", "tampc"))
    parser.add_argument("--configs", default=os.path.join(ROOT, "..", "shared", "thesis-configs"))
    parser.add_argument("--outline", default=os.path.join(ROOT, "outlines", "thesis.tp"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=30)
    args = parser.parse_args()
    print(f"{'domain':40} {'scene':22} {'max':>4} {'want':>4} {'got':>4} {'total':>6} {'ms':>8}")
    for domain, scene, max_length, want in CASES:
        cmd = [args.tampc, args.outline, "--domain", os.path.join(args.configs, domain + ".txt"),
               "--scene", os.path.join(args.configs, scene + ".txt"), "--max-length", str(max_length)]
        best, code, total = None, None, ""
        for _ in range(args.runs):
            start = time.perf_counter()
            try:
                proc = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout)
                code = proc.returncode
                m = re.search(r"total length (\d+)", proc.stdout)
                total = m.group(1) if m else ""
            except subprocess.TimeoutExpired:
                code, total = "t/o", ""
            elapsed = (time.perf_counter() - start) * 1000
            best = elapsed if best is None else min(best, elapsed)
            if code == "t/o":
                break
        print(f"{domain:40} {scene:22} {max_length:>4} {want:>4} {str(code):>4} {total:>6} {best:8.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
