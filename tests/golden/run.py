#!/usr/bin/env python3
"""Runs one golden test: a tampc invocation whose stdout, stderr and exit code are compared with
the expectation files beside the input.

  tests/golden/<suite>/NAME.tp|.txt   input; the command is the template in <suite>/command with
                                      {file} replaced by the input's path
  tests/golden/<suite>/NAME.case      a whole command line instead (shell words, {dir} = suite;
                                      leading NAME=VALUE words set the environment, as in sh)
  NAME.out, NAME.err                  expected stdout and stderr (absent = must be empty)
  NAME.exit                           expected exit code (absent = 0, or 2 for fail_* files)

In stderr, "after 0.123 s" (the progress lines of `--optimize`) reads "after T s".

A file named fail_* must exit non-zero and print an error; every other file must exit 0 (or the
code in NAME.exit, which must not be 2 unless the name starts with fail_). Set TAMPC_UPDATE=1 to
rewrite the expectations from the actual output after reviewing the change.
"""
import argparse
import os
import re
import shlex
import subprocess
import sys


def read(path):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return f.read()
    except FileNotFoundError:
        return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--tampc", required=True)
    parser.add_argument("input")
    args = parser.parse_args()

    root = os.getcwd()
    input_path = os.path.relpath(args.input, root)
    suite = os.path.dirname(input_path)
    stem, ext = os.path.splitext(input_path)
    name = os.path.basename(stem)

    if ext == ".case":
        words = shlex.split(read(input_path).replace("{dir}", suite))
    else:
        template = read(os.path.join(suite, "command"))
        if template is None:
            print(f"{suite}/command is missing", file=sys.stderr)
            return 1
        words = shlex.split(template.replace("{file}", input_path).replace("{dir}", suite))

    env = dict(os.environ)
    while words and "=" in words[0] and words[0].split("=", 1)[0].isidentifier():
        variable, value = words.pop(0).split("=", 1)
        env[variable] = value

    result = subprocess.run([args.tampc] + words, capture_output=True, timeout=300, env=env)
    out = result.stdout.decode("utf-8", errors="replace")
    err = result.stderr.decode("utf-8", errors="replace")
    code = result.returncode
    # The times of `--optimize`'s progress lines vary from run to run; the lengths do not.
    err = re.sub(r"after \d+\.\d+ s", "after T s", err)

    is_fail = name.startswith("fail_")
    expected_code_text = read(stem + ".exit")
    expected_code = int(expected_code_text) if expected_code_text else (2 if is_fail else 0)

    problems = []
    if code < 0:
        problems.append(f"tampc was killed by signal {-code}")
    if is_fail and (code == 0 or "error:" not in err):
        problems.append("a fail_ file must exit non-zero with an error")
    if not is_fail and ("error:" in err or code == 2):
        problems.append("only fail_ files may produce errors")

    if os.environ.get("TAMPC_UPDATE") and not problems:
        for suffix, text in ((".out", out), (".err", err)):
            path = stem + suffix
            if text:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(text)
            elif os.path.exists(path):
                os.remove(path)
        default = 2 if is_fail else 0
        if code != default:
            with open(stem + ".exit", "w") as f:
                f.write(f"{code}\n")
        elif os.path.exists(stem + ".exit"):
            os.remove(stem + ".exit")
        return 0

    if code != expected_code:
        problems.append(f"exit code {code}, expected {expected_code}")
    for suffix, actual in ((".out", out), (".err", err)):
        expected = read(stem + suffix) or ""
        if actual != expected:
            import difflib
            diff = "".join(difflib.unified_diff(expected.splitlines(True), actual.splitlines(True),
                                                stem + suffix, "actual"))
            problems.append(f"{suffix} differs:\n{diff}")

    if problems:
        print(f"command: tampc {shlex.join(words)}")
        for problem in problems:
            print(problem)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
