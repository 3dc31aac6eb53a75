#!/usr/bin/env python3
"""Times `tampc wp --check` on generated teaching programs (issue 17, part 5): a sequence of N
assignments `x := x*y + 1`, and N sequential `if`s. Prints one table: statements, then the wall
time of each binary given, the binaries run alternately (old, new, old, new, ...) so that the
machine's drift hits both alike; the best of --runs. `t/o` is a run cut off by --timeout.
Not a test: it checks nothing beyond printing each run's exit code next to its time.

usage: wp_sequence.py --tampc OLD --tampc NEW [--sizes 500 1000 2000] [--ifs 8 12 16] [--runs 2]
"""
import argparse
import os
import subprocess
import tempfile
import time


def sequence(n):
    body = ";\n".join("  x := x*y + 1" for _ in range(n))
    return f"program seq(y: Int)\n  requires y == 1 && x == 0\n  ensures x == {n}\n{{\n{body}\n}}\n"


def ifs(n):
    body = ";\n".join(f"  if x > {i} -> x := x - 1 [] x <= {i} -> x := x + 2 fi" for i in range(n))
    return f"program ifs()\n  requires x >= 0\n  ensures x >= -{n}\n{{\n{body}\n}}\n"


def timed(tampc, path, timeout):
    start = time.monotonic()
    try:
        r = subprocess.run([tampc, "wp", path, "--check"], capture_output=True, timeout=timeout)
        return time.monotonic() - start, str(r.returncode)
    except subprocess.TimeoutExpired:
        return None, "t/o"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--tampc", action="append", required=True)
    parser.add_argument("--sizes", type=int, nargs="*", default=[500, 1000, 2000])
    parser.add_argument("--ifs", type=int, nargs="*", default=[8, 12, 16])
    parser.add_argument("--runs", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=120)
    args = parser.parse_args()
    cases = [("x := x*y + 1", n, sequence(n)) for n in args.sizes] + [("if ... fi", n, ifs(n)) for n in args.ifs]
    header = "statement      count  " + "  ".join(f"{'binary ' + str(i + 1):>16}" for i in range(len(args.tampc)))
    print(header)
    with tempfile.TemporaryDirectory() as work:
        for kind, n, text in cases:
            path = os.path.join(work, f"case{n}.tp")
            with open(path, "w") as f:
                f.write(text)
            best = [None] * len(args.tampc)
            codes = [""] * len(args.tampc)
            for _ in range(args.runs):
                for i, tampc in enumerate(args.tampc):
                    if codes[i] == "t/o":
                        continue  # a binary that timed out once is not run again on this case
                    seconds, codes[i] = timed(tampc, path, args.timeout)
                    if seconds is not None and (best[i] is None or seconds < best[i]):
                        best[i] = seconds
            cells = [f"{'t/o' if b is None else f'{b:.2f} s'} (exit {c})" for b, c in zip(best, codes)]
            print(f"{kind:<14} {n:>5}  " + "  ".join(f"{c:>16}" for c in cells), flush=True)


if __name__ == "__main__":
    main()
