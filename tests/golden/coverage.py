#!/usr/bin/env python3
"""Every diagnostic code in src/frontend/diagnostic_kinds.def must appear in the expected stderr
of at least one fail_* golden test, so no diagnostic exists that no test has ever seen.

A few codes guard a phase against input that an earlier phase already rejects, so no command
line can produce them; a unit test produces each of those instead, and they are listed here
with the test that does (a code moves back to the golden rule as soon as a golden can reach it)."""
import glob
import re
import sys

UNIT_TESTED = {
    "E0508": "tests/unit/runtime/test_supported.cpp",  # a `do` loop: E0211 rejects it first
    "E0509": "tests/unit/runtime/test_supported.cpp",  # state without a table: every `state` has one
}

registry = open("src/frontend/diagnostic_kinds.def", encoding="utf-8").read()
codes = set(re.findall(r'^TAMPC_DIAG\(\s*\w+\s*,\s*"([EW]\d{4})"', registry, re.M))
seen = set()
for path in glob.glob("tests/golden/**/*.err", recursive=True):
    seen.update(re.findall(r"\[([EW]\d{4})\]", open(path, encoding="utf-8", errors="replace").read()))
for code, test in UNIT_TESTED.items():
    if f"[{code}]" in open(test, encoding="utf-8").read():
        seen.add(code)
missing = sorted(codes - seen)
unknown = sorted(seen - codes)
if missing:
    print("diagnostic codes no golden test produces: " + ", ".join(missing))
if unknown:
    print("codes in golden files that the registry does not know: " + ", ".join(unknown))
sys.exit(1 if missing or unknown else 0)
