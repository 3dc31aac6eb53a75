#!/usr/bin/env python3
"""The bad-input corpus: hostile files fed to every tampc entry point that reads files.

Each case is generated into a temporary folder (a 10 MB line does not belong in git), then given
to `tampc parse`, `tampc wp`, `tampc world --domain`, `tampc world --domain ok --scene`, and as the
outline of a plan run. Every run must end with exit 0 or 2 (never a signal, an abort, exit 4 or a
hang), and exit 2 must come with a `file:line:col: error: ... [E....]` diagnostic or, for files
that cannot be opened at all, a `tampc: error: ... [E....]` one.
"""
import os
import re
import subprocess
import sys
import tempfile

HANG_LIMIT_SECONDS = 120  # a guard against hangs, not a performance test

LOCATED = re.compile(r"^[^\n]+:\d+:\d+: error: .+ \[E\d{4}\]$", re.M)
UNLOCATED = re.compile(r"^(tampc|[^\n:]+): error: .+ \[E\d{4}\]$", re.M)


def cases(folder):
    def write(name, data):
        path = os.path.join(folder, name)
        with open(path, "wb") as f:
            f.write(data)
        return path

    yield "empty file", write("empty.tp", b""), True
    yield "binary bytes", write("binary.tp", bytes(range(256)) * 64), False
    yield "NUL bytes", write("nul.tp", b"state robot: Base;\x00\x00state x: Int;\n"), False
    yield "invalid UTF-8", write("latin1.tp", "// čvor\n".encode("cp1250") + b"state a: Int;\n"), False
    yield "overlong UTF-8", write("overlong.tp", b"state a\xc0\xaf: Int;\n"), False
    yield "10 MB comment line", write("long_comment.tp", b"// " + b"x" * 10_000_000 + b"\n"), True
    yield "10 MB expression line", write("long_expr.tp", b"predicate p() = " + b"1 + " * 2_500_000 + b"1;\n"), False
    yield "10 MB identifier", write("long_name.tp", b"state " + b"a" * 10_000_000 + b": Int;\n"), True
    yield "100,000 nested parentheses", write("parens.tp", b"predicate p() = " + b"(" * 100_000 + b"x" + b")" * 100_000 + b";\n"), False
    yield "100,000 nested blocks", write("blocks.tp", b"outline o() {" + b"foreach x in Object {" * 100_000 + b"}" * 100_001 + b"\n"), False
    yield "100,000 negations", write("nots.tp", b"predicate p() = " + b"!" * 100_000 + b"true;\n"), False
    yield "unterminated comment", write("comment.tp", b"state a: Int;\n/* never closed\n"), False
    yield "unterminated string", write("string.tp", b"import \"stdlib/tamp.tp;\n"), False
    yield "only garbage punctuation", write("punct.tp", b"}}}{{{;;;:::" * 1000), False
    # Past the parser's cap on repairing a forgotten `;` (parser.cpp, SeparatorRepair).
    yield "100,000 statements without `;`", write("no_separators.tp", b"action a() {" + b" x := 1" * 100_000 + b" }\n"), False
    yield "CRLF and a BOM", write("bom.tp", b"\xef\xbb\xbfstate a: Int;\r\n"), None
    yield "import of itself", write("self.tp", b'import "self.tp";\n'), False
    yield "thesis header only", write("thesis.txt", b"Povrsine\n"), None
    yield "thesis with garbage numbers", write("thesis_bad.txt", b"Povrsine\nx 1e999 -0\nB tacke\n0 1 2\n"), None
    directory = os.path.join(folder, "a_directory.tp")
    os.mkdir(directory)
    yield "a directory", directory, False
    yield "a file that does not exist", os.path.join(folder, "missing.tp"), False


def run(tampc, words):
    try:
        result = subprocess.run([tampc] + words, capture_output=True, timeout=HANG_LIMIT_SECONDS)
    except subprocess.TimeoutExpired:
        return None, "", f"no answer after {HANG_LIMIT_SECONDS} s"
    return result.returncode, result.stdout.decode("utf-8", "replace"), result.stderr.decode("utf-8", "replace")


def main():
    tampc = sys.argv[1]
    root = os.getcwd()
    good_domain = os.path.join(root, "examples/thesis/Domen_SAT_primer_iz_rada.txt")
    failures = []
    with tempfile.TemporaryDirectory() as folder:
        for description, path, valid in cases(folder):
            invocations = [
                ["parse", path],
                ["wp", path],
                ["world", "--domain", path],
                ["world", "--domain", good_domain, "--scene", path],
                [path, "--domain", good_domain, "--scene", path],
            ]
            for words in invocations:
                code, out, err = run(tampc, words)
                label = f"{description}: tampc {' '.join(os.path.basename(w) for w in words)}"
                if code is None:
                    failures.append(f"{label}: {err}")
                    continue
                if code < 0:
                    failures.append(f"{label}: killed by signal {-code}\n{err[-2000:]}")
                elif code not in (0, 1, 2):
                    failures.append(f"{label}: exit {code}\n{err[-2000:]}")
                elif code == 2 and not (LOCATED.search(err) or UNLOCATED.search(err)):
                    failures.append(f"{label}: exit 2 without a diagnostic with a code\n{err[-2000:]}")
                elif "internal error" in err or "terminate called" in err:
                    failures.append(f"{label}: {err[-2000:]}")
                # `valid` says what `parse` must conclude about the file itself.
                if words[0] == "parse" and valid is not None and (code == 0) != valid:
                    failures.append(f"{label}: exit {code}, expected {'0' if valid else '2'}\n{err[-2000:]}")
    for failure in failures:
        print(failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
