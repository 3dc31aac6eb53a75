#!/usr/bin/env python3
"""The planner's progress line (src/cli/progress.h) on a terminal, and its absence elsewhere.

Runs plans with stderr on a pseudo-terminal and TAMPC_PROGRESS_AFTER_MS=0 (the test hook that
starts the display at once instead of after a second), and checks that
  - the line is drawn (`tampc: planning, iteration N of M of the loop at line L, ...`) and erased
    before anything else is written, so stderr, once the line's redraws are taken out, is what it
    is without a terminal, and stdout is unchanged;
  - `--quiet` draws nothing on the terminal;
  - nothing is drawn when stderr is not a terminal.

usage: progress_line.py TAMPC
"""
import os
import pty
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
THESIS = os.path.join(ROOT, "examples", "thesis")
CASES = {
    "a plan": ["outlines/thesis.tp", "--domain", f"{THESIS}/Domen_SAT_2blokiranja.txt",
               "--scene", f"{THESIS}/Scena_SAT_10predmeta.txt", "--max-length", "300"],
    "no plan": ["outlines/thesis.tp", "--domain", f"{THESIS}/Domen_UNSAT_zbog_blokiranja_u_masini.txt",
                "--scene", f"{THESIS}/Scena_UNSAT.txt", "--max-length", "300"],
}
CLEAR = "\r\033[K"
LINE = re.compile(r"tampc: planning, (iteration \d+ of \d+ of the loop at line \d+|segment \d+), "
                  r"\d+ backtracks?, \d+\.\d s")


def on_terminal(cmd, env):
    """Runs cmd with stderr on a pseudo-terminal; returns (exit code, stdout, what the terminal got)."""
    master, slave = pty.openpty()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=slave, env=env, cwd=ROOT)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:  # EIO: the child closed its end
            break
        if not data:
            break
        chunks.append(data)
    out = proc.stdout.read()
    proc.wait(timeout=300)
    os.close(master)
    # The terminal's line discipline writes each "\n" as "\r\n".
    return proc.returncode, out.decode(), b"".join(chunks).decode().replace("\r\n", "\n")


def main():
    tampc = sys.argv[1]
    env = dict(os.environ, TAMPC_PROGRESS_AFTER_MS="0")
    problems = []
    for name, args in CASES.items():
        plain = subprocess.run([tampc] + args, capture_output=True, text=True, env=env, cwd=ROOT, timeout=300)
        if "tampc: planning" in plain.stderr:
            problems.append(f"{name}: a progress line on a stderr that is not a terminal")
        code, out, shown = on_terminal([tampc] + args, env)
        if code != plain.returncode or out != plain.stdout:
            problems.append(f"{name}: on a terminal, exit {code} and stdout differ from exit {plain.returncode}")
        drawn = [part for part in shown.split(CLEAR)[:-1] if part]
        if not drawn:
            problems.append(f"{name}: no progress line on the terminal:\n{shown!r}")
        for part in drawn:
            if not LINE.fullmatch(part):
                problems.append(f"{name}: unexpected progress text {part!r}")
        if not shown.count(CLEAR) >= 2 or shown.split(CLEAR)[-1] != plain.stderr:
            problems.append(f"{name}: the line is not erased before the rest of stderr:\n{shown!r}")
        _, _, quiet = on_terminal([tampc] + args + ["--quiet"], env)
        if "tampc: planning" in quiet or CLEAR in quiet:
            problems.append(f"{name}: `--quiet` still draws the progress line:\n{quiet!r}")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
