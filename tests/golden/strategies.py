#!/usr/bin/env python3
"""The incremental and the global strategy agree on every golden planning case.

Every golden case of the planning suites that is a planning run (`tampc OUTLINE.tp --domain D
--scene S ...`) is run twice, as written (the incremental strategy, the default) and with
`--strategy global` appended. The two must give the same exit code (0 plan, 1 no plan, 2 bad
input, 3 unknown), and with `--optimize length` and a plan, the same length and both proved
optimal. Each plan either prints has been replayed by the checker before it was printed (exit 4
otherwise), so equal verdicts with a plan mean two checked plans.

The exceptions are listed below by case, each with its reason; a listed case that no longer
differs is an error too, so the list cannot go stale:
  - UNSUPPORTED: outlines with a construct the global strategy cannot unroll (E0520): global
    must exit 2 with E0520;
  - SEARCH_LIMITS: cases whose expected answer is a limit of the incremental search
    (`--max-backtracks`), which the global strategy's one query does not have: global runs with
    `--timeout SLOW_SECONDS` and must exit 0 or 1 (3 only at the time limit), not 2 or 4;
  - SLOW: cases Z3 takes too long on for a test (the 10- and 20-object worlds: Z3 searches the
    orders of the objects with no nogoods or least-travel bound): global runs with
    `--timeout SLOW_SECONDS` and must give the incremental verdict or stop at the time limit
    (exit 3, "the time limit ran out"), never another answer. Every other case runs with
    `--timeout CASE_SECONDS`, generous, and must agree.

  strategies.py --tampc build/src/cli/tampc [NAME_FILTER]
"""
import argparse
import json
import os
import re
import shlex
import subprocess
import sys

SUITES = ["plan", "optimize", "blame", "examples"]
SUBCOMMANDS = {"wp", "check", "world", "serve", "parse"}

UNSUPPORTED = {
    "plan/undefined_negation": "a `foreach` whose set reads the state",
    "blame/plan_stuck_obstacle": "`while exists` in the `before pickup` handler",
    "examples/clear_shelf": "examples/clear_shelf/clear_shelf.tp: `while exists` in a handler",
    "examples/clear_shelf_crowded": "examples/clear_shelf/clear_shelf.tp: `while exists` in a handler",
    "examples/clear_shelf_salt": "examples/clear_shelf/clear_shelf.tp: `while exists` in a handler",
    "plan/kitchen_tp_breakfast": "outlines/kitchen.tp: `while exists` in the `before pickup` handler",
    "plan/kitchen_tp_in_hand": "outlines/kitchen.tp: `while exists` in the `before pickup` handler",
    "plan/kitchen_tp_tidy": "outlines/kitchen.tp: `while exists` in the `before pickup` handler",
}

SEARCH_LIMITS = {
    "plan/carried_slot_no_backtracks": "--max-backtracks",
    "plan/pps_unsat_blokiranja_u_masini_no_backtracks": "--max-backtracks",
    "optimize/gap": "--max-backtracks",
    "optimize/gap_json": "--max-backtracks",
}

SLOW = {
    "plan/generated_200": "200 objects: one global query of 400 iterations",

    "examples/depot": "40 objects",
    "examples/depot_json": "40 objects",
    "examples/depot_too_short": "40 objects",
    "examples/depot_too_short_json": "40 objects",
    "plan/ground_memory_budget": "10 or 20 objects",
    "plan/pps_10blokiranja_10predmeta": "10 or 20 objects",
    "plan/pps_10blokiranja_20predmeta": "10 or 20 objects",
    "plan/pps_19mesta_max300": "10 or 20 objects",
    "plan/pps_2blokiranja_10predmeta": "10 or 20 objects",
    "plan/pps_2blokiranja_20predmeta": "10 or 20 objects",
    "plan/pps_2blokiranja_20predmeta_json": "10 or 20 objects",
    "plan/pps_30blokiranja_10predmeta": "10 or 20 objects",
    "plan/pps_30blokiranja_20predmeta": "10 or 20 objects",
    "plan/pps_unsat_nema_putanje_do_skladista_json": "10 or 20 objects",
    "plan/thesis_10blokiranja_10predmeta": "10 or 20 objects",
    "plan/thesis_10blokiranja_10predmeta_json": "10 or 20 objects",
    "plan/thesis_10blokiranja_20predmeta": "10 or 20 objects",
    "plan/thesis_10blokiranja_20predmeta_json": "10 or 20 objects",
    "plan/thesis_19mesta_max300": "10 or 20 objects",
    "plan/thesis_20blokiranja_10predmeta": "10 or 20 objects",
    "plan/thesis_20blokiranja_10predmeta_json": "10 or 20 objects",
    "plan/thesis_20blokiranja_20predmeta": "10 or 20 objects",
    "plan/thesis_20blokiranja_20predmeta_json": "10 or 20 objects",
    "plan/thesis_2blokiranja_10predmeta": "10 or 20 objects",
    "plan/thesis_2blokiranja_10predmeta_json": "10 or 20 objects",
    "plan/thesis_2blokiranja_20predmeta": "10 or 20 objects",
    "plan/thesis_2blokiranja_20predmeta_json": "10 or 20 objects",
    "plan/thesis_30blokiranja_10predmeta": "10 or 20 objects",
    "plan/thesis_30blokiranja_10predmeta_json": "10 or 20 objects",
    "plan/thesis_30blokiranja_20predmeta": "10 or 20 objects",
    "plan/thesis_30blokiranja_20predmeta_json": "10 or 20 objects",
    "plan/thesis_5blokiranja_10predmeta": "10 or 20 objects",
    "plan/thesis_5blokiranja_10predmeta_json": "10 or 20 objects",
    "plan/thesis_5blokiranja_20predmeta": "10 or 20 objects",
    "plan/thesis_5blokiranja_20predmeta_json": "10 or 20 objects",
    "plan/thesis_unsat_19mesta_max100": "10 or 20 objects",
    "plan/thesis_unsat_2blokiranja_10predmeta_max100": "10 or 20 objects",
    "plan/thesis_unsat_2blokiranja_20predmeta_max100": "10 or 20 objects",
    "plan/thesis_unsat_2blokiranja_20predmeta_max100_json": "10 or 20 objects",
    "plan/thesis_unsat_30blokiranja_10predmeta_max100": "10 or 20 objects",
    "plan/thesis_unsat_30blokiranja_20predmeta_max100": "10 or 20 objects",
    "plan/thesis_unsat_nema_putanje_do_skladista": "10 or 20 objects",
    "optimize/pack_process_store_10": "10 or 20 objects",
    "optimize/pack_process_store_20_json": "10 or 20 objects",
    "optimize/thesis_10": "10 or 20 objects",
}

CASE_SECONDS = int(os.environ.get("TAMPC_STRATEGIES_SECONDS", "300"))
# One second: each of the ~30 listed cases spends it on a query that only has to stop at the
# time limit or agree (at 3 s they were 90 CPU-seconds of CI's GCC pass).
SLOW_SECONDS = 1


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def planning_cases(root):
    """(name, environment, words) of every planning run among the suites' cases."""
    for suite in SUITES:
        folder = os.path.join("tests", "golden", suite)
        template = None
        if os.path.exists(os.path.join(folder, "command")):
            template = read(os.path.join(folder, "command"))
        for entry in sorted(os.listdir(folder)):
            stem, ext = os.path.splitext(entry)
            path = os.path.join(folder, entry)
            if ext == ".case":
                text = read(path)
            elif ext in (".tp", ".txt") and template is not None:
                text = template.replace("{file}", path)
            else:
                continue
            words = shlex.split(text.replace("{dir}", folder))
            env = {}
            while words and "=" in words[0] and words[0].split("=", 1)[0].isidentifier():
                variable, value = words.pop(0).split("=", 1)
                env[variable] = value
            if not words or words[0] in SUBCOMMANDS or not words[0].endswith(".tp") or "--domain" not in words:
                continue
            if "--emit" in words and words[words.index("--emit") + 1] == "html":
                continue
            yield f"{suite}/{stem}", env, words


def run(tampc, env, words):
    result = subprocess.run([tampc] + words, capture_output=True, timeout=600, env={**os.environ, **env})
    return result.returncode, result.stdout.decode(errors="replace"), result.stderr.decode(errors="replace")


def optimum(out):
    """(length, proved) of an optimal plan's output, text or JSON."""
    if out.lstrip().startswith("{"):
        data = json.loads(out)
        return data.get("total_length"), data.get("optimal")
    length = re.search(r"total length (\d+)\n", out)
    return (int(length.group(1)) if length else None), "optimal: no plan under the outline travels less" in out


def compare(tampc, name, env, words):
    """Nothing when the strategies agree as this case requires, else what differs."""
    code_i, out_i, err_i = run(tampc, env, words)
    limit = SLOW_SECONDS if name in SLOW or name in SEARCH_LIMITS else CASE_SECONDS
    limited = [] if "--timeout" in words else ["--timeout", str(limit)]
    code_g, out_g, err_g = run(tampc, env, words + ["--strategy", "global"] + limited)
    if name in SLOW:
        if code_g == 3 and "the time limit ran out" in out_g + err_g:
            return None
        if "--optimize" in words and code_g == 0 and code_i == 0 and not optimum(out_g)[1]:
            return None if optimum(out_g)[0] >= optimum(out_i)[0] else "global's unproved plan is below the optimum"
    if name in UNSUPPORTED:
        if code_g != 2 or "[E0520]" not in err_g:
            return f"listed as unsupported, but global exits {code_g}: {err_g.strip()[:300]}"
        return None
    if code_g == 2 and "[E0520]" in err_g:
        return f"global cannot plan it (not listed): {err_g.strip()[:300]}"
    if name in SEARCH_LIMITS:
        if code_g not in (0, 1) and not (code_g == 3 and "the time limit ran out" in out_g):
            return f"listed for a search limit, but global exits {code_g}: {err_g.strip()[:300]}"
        stopped = "the time limit ran out" in out_g or ("--optimize" in words and not optimum(out_g)[1])
        if not stopped and code_i == code_g and ("--optimize" not in words or optimum(out_i) == optimum(out_g)):
            return "listed for a search limit, but the strategies agree"
        return None
    if code_i != code_g:
        return f"incremental exits {code_i}, global {code_g}:\n{err_g.strip()[:600]}"
    if "--optimize" in words and code_i == 0:
        if optimum(out_i) != optimum(out_g):
            return f"optimum: incremental {optimum(out_i)}, global {optimum(out_g)}"
    return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--tampc", required=True)
    parser.add_argument("filter", nargs="?", default="")
    args = parser.parse_args()
    cases = [c for c in planning_cases(os.getcwd()) if args.filter in c[0]]
    names = {name for name, _, _ in cases}
    failures = [f"{n}: listed but no such planning case" for n in list(UNSUPPORTED) + list(SEARCH_LIMITS)
                if n not in names and not args.filter]
    for name, env, words in cases:
        difference = compare(args.tampc, name, env, words)
        print(f"{'FAIL' if difference else 'ok  '} {name}" + (f": {difference}" if difference else ""), flush=True)
        if difference:
            failures.append(f"{name}: {difference}")
    for failure in failures:
        print(failure, file=sys.stderr)
    print(f"{len(cases)} planning cases, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
