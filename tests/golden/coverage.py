#!/usr/bin/env python3
"""Every diagnostic code in src/frontend/diagnostic_kinds.def must appear in the expected stderr
of at least one fail_* golden test, so no diagnostic exists that no test has ever seen."""
import glob
import re
import sys

registry = open("src/frontend/diagnostic_kinds.def", encoding="utf-8").read()
codes = set(re.findall(r'^TAMPC_DIAG\(\s*\w+\s*,\s*"([EW]\d{4})"', registry, re.M))
seen = set()
for path in glob.glob("tests/golden/**/*.err", recursive=True):
    seen.update(re.findall(r"\[([EW]\d{4})\]", open(path, encoding="utf-8", errors="replace").read()))
missing = sorted(codes - seen)
unknown = sorted(seen - codes)
if missing:
    print("diagnostic codes no golden test produces: " + ", ".join(missing))
if unknown:
    print("codes in golden files that the registry does not know: " + ", ".join(unknown))
sys.exit(1 if missing or unknown else 0)
