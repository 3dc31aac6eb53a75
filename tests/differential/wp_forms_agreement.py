#!/usr/bin/env python3
"""Property test: the passive and the expanded wp give the same verdicts (docs/wp.md, "Two forms").

For every program given on the command line, and for random small programs (assignments,
concurrent assignments, `skip`, `abort`, `if`s with overlapping or missing guards, top-level
loops with invariants and bounds), `tampc wp FILE --check --form expanded` and
`--form passive` must give the same verdict for every obligation, and the same obligation names.
Unknown on either side is no disagreement. The random programs use a fixed seed, so a failure
can be reproduced; a disagreeing program is printed whole.

usage: wp_forms_agreement.py --tampc TAMPC [--random N] [--seed S] FILE.tp ...
"""
import argparse
import os
import random
import re
import subprocess
import sys
import tempfile

from report import report

OBLIGATION = re.compile(r"^  (\S+) \(.*\): ")
VERDICT = re.compile(r"^    (valid|fails|unknown)\b")
VARS = ["x", "y", "z"]


def verdicts(tampc, path, form, seconds):
    out = subprocess.run([tampc, "wp", path, "--check", "--form", form, "--timeout", str(seconds)],
                         capture_output=True, text=True, timeout=300)
    found, current = {}, None
    for line in out.stdout.splitlines():
        if m := OBLIGATION.match(line):
            current = m.group(1)
        elif current and (m := VERDICT.match(line)):
            found[current] = m.group(1)
            current = None
    return out.returncode, found, out.stdout + out.stderr


def expr(rng, depth=0):
    if depth > 1 or rng.random() < 0.4:
        return rng.choice(VARS + ["a", str(rng.randint(-2, 3))])
    op = rng.choice(["+", "-", "*", "+"])
    return f"({expr(rng, depth + 1)} {op} {expr(rng, depth + 1)})"


def cond(rng):
    return f"{expr(rng)} {rng.choice(['<', '<=', '==', '!=', '>=', '>'])} {expr(rng)}"


def statements(rng, depth, count):
    out = []
    for _ in range(count):
        r = rng.random()
        if r < 0.45 or depth > 1:
            out.append(f"{rng.choice(VARS)} := {expr(rng)}")
        elif r < 0.55:
            a, b = rng.sample(VARS, 2)
            out.append(f"{a}, {b} := {expr(rng)}, {expr(rng)}")
        elif r < 0.6:
            out.append(rng.choice(["skip", "abort"]))
        else:
            branches = [f"{cond(rng)} -> {statements(rng, depth + 1, rng.randint(1, 2))}"
                        for _ in range(rng.randint(1, 3))]
            out.append("if " + " [] ".join(branches) + " fi")
    return ";\n  ".join(out)


def program(rng, index):
    parts = [statements(rng, 0, rng.randint(1, 4))]
    if rng.random() < 0.3:
        invariant = rng.choice(["x >= 0", "x >= 0 && y >= a", "true"])
        parts.append(f"do x > 0\n    invariant {invariant}\n    decreases x\n"
                     f"  -> x := x - 1; {statements(rng, 1, 1)}\n  od")
        parts.append(statements(rng, 0, rng.randint(1, 2)))
    return (f"program p{index}(a: Int)\n  requires {cond(rng)}\n  ensures {cond(rng)}\n"
            "{\n  " + ";\n  ".join(parts) + "\n}\n")


def compare(tampc, path, text, problems, seconds=5):
    code_e, expanded, out_e = verdicts(tampc, path, "expanded", seconds)
    code_p, passive, out_p = verdicts(tampc, path, "passive", seconds)
    if code_e not in (0, 1, 3) or code_p not in (0, 1, 3):
        if code_e == code_p == 2:
            return 0, 0  # both refuse the input (not a program, or bad random text)
        problems.append(f"{path}: exit {code_e} expanded, {code_p} passive\n{out_e}\n{out_p}\n{text}")
        return 0, 0
    if set(expanded) != set(passive):
        problems.append(f"{path}: obligations {sorted(expanded)} expanded, {sorted(passive)} passive\n{text}")
        return 0, 0
    decided = 0
    for name, verdict in expanded.items():
        if "unknown" in (verdict, passive[name]):
            continue
        decided += 1
        if verdict != passive[name]:
            problems.append(f"{path}: {name}: expanded says {verdict}, passive says {passive[name]}\n{text}")
    return len(expanded), decided


def compare_each(tampc, cases, seconds):
    """Per case (path, text): its obligations compared, those decided by both, its disagreements."""
    results = {}
    for path, text in cases:
        problems = []
        c, d = compare(tampc, path, text, problems, seconds)
        results[path] = (c, d, problems)
    return results


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--tampc", required=True)
    parser.add_argument("--random", type=int, default=60)
    parser.add_argument("--seed", type=int, default=17)
    parser.add_argument("files", nargs="*")
    args = parser.parse_args()
    rng = random.Random(args.seed)
    with tempfile.TemporaryDirectory() as work:
        cases = [(path, "") for path in args.files]
        for i in range(args.random):
            text = program(rng, i)
            path = os.path.join(work, f"random{i}.tp")
            with open(path, "w") as f:
                f.write(text)
            cases.append((path, text))
        results = compare_each(args.tampc, cases, 5)
        compared = sum(c for c, _, _ in results.values())
        decided = sum(d for _, d, _ in results.values())
        # Z3's limit is wall time, so a loaded machine leaves more obligations unknown, and too
        # few decided fails the test (it did once, beside a build). Then the cases with an
        # unknown are asked again with four times the time, and their second answers replace
        # the first. A quiet machine decides enough at once, so only a loaded run pays for this.
        if decided < compared * 3 // 4:
            undecided = [(path, text) for path, text in cases if results[path][1] < results[path][0]]
            results.update(compare_each(args.tampc, undecided, 20))
            compared = sum(c for c, _, _ in results.values())
            decided = sum(d for _, d, _ in results.values())
        problems = [p for _, _, ps in results.values() for p in ps]
    return report(problems, compared, decided)


if __name__ == "__main__":
    sys.exit(main())
