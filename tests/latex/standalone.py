#!/usr/bin/env python3
"""`tampc wp FILE --format latex --standalone` compiles with pdflatex, cleanly, for every shipped
program: no error, no LaTeX or package warning, no overfull or underfull box (a formula that runs
into the margin is the usual way a printed derivation goes wrong). Each file is printed with
`--steps`, so the derivations are typeset too, and with `--check` where the verdicts matter (the
teaching programs: their counterexamples are printed text). A file whose wp is an error (exit 2,
e.g. too large to print) is skipped: it has no document.

usage: standalone.py --tampc TAMPC --pdflatex PDFLATEX [--check-under DIR] FILE.tp ...
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

BAD = re.compile(r"^(LaTeX Warning|Package \S+ Warning|LaTeX Font Warning|Overfull|Underfull|! )", re.M)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tampc", required=True)
    ap.add_argument("--pdflatex", required=True)
    ap.add_argument("--check-under", default="outlines/teaching/")
    ap.add_argument("files", nargs="+")
    args = ap.parse_args()
    if not os.path.exists(args.pdflatex) and subprocess.run(["sh", "-c", "command -v " + args.pdflatex],
                                                            capture_output=True).returncode != 0:
        print(f"no pdflatex at {args.pdflatex}: scripts/install-deps installs texlive-latex-base")
        return 1
    failures, compiled = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        for path in args.files:
            command = [args.tampc, "wp", path, "--steps", "--format", "latex", "--standalone"]
            if args.check_under in path:
                command.append("--check")
            out = subprocess.run(command, capture_output=True, text=True, timeout=600)
            if out.returncode == 2:
                continue
            if out.returncode not in (0, 1, 3) or not out.stdout.startswith("\\documentclass"):
                failures.append(f"{path}: tampc exited {out.returncode}: {out.stderr.strip()}")
                continue
            tex = os.path.join(tmp, "doc.tex")
            with open(tex, "w") as f:
                f.write(out.stdout)
            run = subprocess.run([args.pdflatex, "-interaction=nonstopmode", "-halt-on-error", "doc.tex"],
                                 cwd=tmp, capture_output=True, text=True, timeout=300)
            with open(os.path.join(tmp, "doc.log"), errors="replace") as f:
                log = f.read()
            bad = [m.group(0) + log[m.end():m.end() + 120].split("\n\n")[0] for m in BAD.finditer(log)]
            if run.returncode != 0 or bad:
                failures.append(f"{path}: pdflatex exited {run.returncode}\n    " + "\n    ".join(bad[:5]))
            compiled += 1
    for f in failures:
        print(f)
    print(f"{compiled} documents compiled, {len(failures)} with problems")
    return 1 if failures or compiled == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
