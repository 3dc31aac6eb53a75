#!/usr/bin/env python3
"""Differential test: for every shipped program, `tampc wp FILE --check` and the script of
`tampc wp FILE --format smt2` run through z3 give the same verdict, obligation by obligation.

The two share the wp and the formula, but not the encoding: --check builds Z3 terms through the
API, the script is printed text. A printed formula whose binder captures a state name (issue 17,
part 2) reads differently as text, and this test sees the verdicts part. A verdict is `valid`
(the negation is unsat), `fails` (sat) or `unknown`; unknown on either side is no disagreement,
but the run must decide most obligations, or it says little.

usage: wp_smt2_agreement.py --tampc TAMPC --z3 Z3 FILE.tp ...
"""
import argparse
import re
import subprocess
import sys

from report import report

OBLIGATION = re.compile(r"^  (\S+) \(.*\): ")
VERDICT = re.compile(r"^    (valid|fails|unknown)\b")


def check_verdicts(tampc, path):
    out = subprocess.run([tampc, "wp", path, "--check"], capture_output=True, text=True, timeout=300)
    verdicts, current = {}, None
    for line in out.stdout.splitlines():
        if m := OBLIGATION.match(line):
            current = m.group(1)
        elif current and (m := VERDICT.match(line)):
            verdicts[current] = m.group(1)
            current = None
    return out.returncode, verdicts


def smt2_verdicts(tampc, z3, path):
    script = subprocess.run([tampc, "wp", path, "--format", "smt2"], capture_output=True, text=True, timeout=300)
    if script.returncode != 0:
        return {}
    # -t: each query's own limit, as --check has one: a program whose false obligation z3
    # cannot refute (a recursive definition, outlines/teaching/fib_broken.tp) answers `unknown`
    # there and the script goes on to the next, instead of spending -T on it.
    answer = subprocess.run([z3, "-in", "-T:60", "-t:10000"], input=script.stdout, capture_output=True, text=True,
                            timeout=300)
    verdicts, name = {}, None
    meaning = {"unsat": "valid", "sat": "fails", "unknown": "unknown", "timeout": "unknown"}
    for line in answer.stdout.splitlines():
        line = line.strip()
        if line in meaning and name:
            verdicts[name] = meaning[line]
            name = None
        elif line and not line.startswith("("):
            name = line
    return verdicts


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--tampc", required=True)
    parser.add_argument("--z3", required=True)
    parser.add_argument("files", nargs="+")
    args = parser.parse_args()
    compared = decided = 0
    problems = []
    for path in args.files:
        code, checked = check_verdicts(args.tampc, path)
        if code not in (0, 1) or not checked:
            continue  # an outline (no obligations) or a file that is not a program
        scripted = smt2_verdicts(args.tampc, args.z3, path)
        for name, verdict in checked.items():
            other = scripted.get(name)
            if other is None:
                problems.append(f"{path}: {name}: --check says {verdict}, the smt2 script has no answer")
                continue
            compared += 1
            if "unknown" in (verdict, other):
                continue
            decided += 1
            if verdict != other:
                problems.append(f"{path}: {name}: --check says {verdict}, z3 on the smt2 script says {other}")
    return report(problems, compared, decided)


if __name__ == "__main__":
    sys.exit(main())
