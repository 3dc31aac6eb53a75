#!/usr/bin/env python3
"""A failed `-o FILE` write never destroys an earlier FILE (src/cli/output.cpp).

Writes a plan to FILE, then plans again under a file-size limit smaller than the plan (as a full
disk would): the second run must fail with `cannot write` and exit 2, FILE must hold the first
plan byte for byte, and no temporary file may be left beside it.

usage: failed_write_keeps_file.py TAMPC
"""
import os
import resource
import subprocess
import sys
import tempfile

ARGS = ["outlines/thesis.tp", "--domain", "examples/thesis/Domen_SAT_primer_iz_rada.txt",
        "--scene", "examples/thesis/Scena_SAT_primer_iz_rada.txt", "--max-length", "300", "--emit", "json"]


def limited():
    resource.setrlimit(resource.RLIMIT_FSIZE, (512, 512))


def main():
    tampc = sys.argv[1]
    problems = []
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "plan.json")
        first = subprocess.run([tampc] + ARGS + ["-o", path], capture_output=True, text=True, timeout=120)
        if first.returncode != 0 or not os.path.exists(path):
            print(f"the first run did not write the plan: exit {first.returncode}\n{first.stderr}")
            return 1
        before = open(path, "rb").read()
        if len(before) <= 512:
            print("the plan is too small for the size limit to cut it")
            return 1
        second = subprocess.run([tampc] + ARGS + ["-o", path], capture_output=True, text=True, timeout=120,
                                preexec_fn=limited)
        if second.returncode != 2:
            problems.append(f"the limited run exited {second.returncode}, not 2")
        if "cannot write" not in second.stderr or "[E0601]" not in second.stderr:
            problems.append(f"the limited run did not say what it could not write: {second.stderr!r}")
        if open(path, "rb").read() != before:
            problems.append("the earlier plan.json was changed")
        left = sorted(set(os.listdir(folder)) - {"plan.json"})
        if left:
            problems.append(f"files left beside it: {left}")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
