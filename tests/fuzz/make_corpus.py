#!/usr/bin/env python3
"""Writes the seed corpora corpus/<target>/ from the files the project ships (docs/fuzzing.md).

Run from anywhere; it rewrites only the seeds it makes (files named seed_* and bad_*), so inputs
added by hand or by a fuzzing run (finding_*, and any other name) stay. Seeds come from:
  outline       outlines/, examples/ and stdlib/ sources, the golden .tp inputs
  world_thesis  the thesis domain/scene pairs of examples/thesis and of the golden commands, the
                golden thesis-format files
  world_native  the worlds in our syntax (examples/kitchen, golden .tp/.scene/.domain files)
  plan_json     the stored plans of tests/golden/plancheck
  wp_fragment   every `--stmt/--post/--decl` of a golden command
  plan          the domain/scene pairs of the golden plan and world commands
and every target that reads files gets the bad-input corpus (tests/corpus/run_corpus.py), each
case cut to its first MAX_SEED bytes (a fuzz input longer than the target's -max_len is cut
anyway). A target with two texts takes them separated by a line `%%` (fuzz_input.h).
"""
import glob
import hashlib
import os
import re
import shlex
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
MAX_SEED = 4096
SEPARATOR = b"\n%%\n"

sys.path.insert(0, os.path.join(ROOT, "tests", "corpus"))
import run_corpus  # noqa: E402  (the bad-input corpus's own generator)


def read(path):
    with open(os.path.join(ROOT, path), "rb") as f:
        return f.read()


def slug(text):
    return re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_")[:80]


def is_native(data):
    """Our syntax (a `domain` or `scene` declaration), as opposed to the thesis format."""
    return re.search(rb"^\s*(domain|scene|import)\b", data, re.M) is not None


def golden_commands():
    """(case file, words) of every golden command line, with {dir} and {file} filled in."""
    for case in sorted(glob.glob(os.path.join(ROOT, "tests/golden/**/*.case"), recursive=True)):
        suite = os.path.relpath(os.path.dirname(case), ROOT)
        with open(case, encoding="utf-8") as f:
            words = shlex.split(f.read().replace("{dir}", suite))
        yield os.path.relpath(case, ROOT), words
    for command in sorted(glob.glob(os.path.join(ROOT, "tests/golden/*/command"))):
        suite = os.path.relpath(os.path.dirname(command), ROOT)
        with open(command, encoding="utf-8") as f:
            template = f.read()
        for source in sorted(glob.glob(os.path.join(ROOT, suite, "*.tp")) + glob.glob(os.path.join(ROOT, suite, "*.txt"))):
            rel = os.path.relpath(source, ROOT)
            yield rel, shlex.split(template.replace("{file}", rel).replace("{dir}", suite))


def option(words, name):
    for i, w in enumerate(words):
        if w == name and i + 1 < len(words):
            return words[i + 1]
        if w.startswith(name + "="):
            return w.split("=", 1)[1]
    return None


def world_pairs():
    """(name, domain bytes, scene bytes or None) of every world a golden command or example loads."""
    seen = set()
    for case, words in golden_commands():
        domain, scene = option(words, "--domain"), option(words, "--scene")
        if domain is None or not os.path.isfile(os.path.join(ROOT, domain)):
            continue
        if scene is not None and not os.path.isfile(os.path.join(ROOT, scene)):
            scene = None
        if (domain, scene) in seen:
            continue
        seen.add((domain, scene))
        yield slug(os.path.basename(domain) + "__" + os.path.basename(scene or "")), read(domain), scene and read(scene)


def seeds():
    """(target, name, bytes) of every seed."""
    sources = sorted(set(glob.glob(os.path.join(ROOT, "outlines/**/*.tp"), recursive=True)
                         + glob.glob(os.path.join(ROOT, "examples/**/*.tp"), recursive=True)
                         + glob.glob(os.path.join(ROOT, "stdlib/*.tp"))
                         + glob.glob(os.path.join(ROOT, "tests/golden/**/*.tp"), recursive=True)
                         + glob.glob(os.path.join(ROOT, "tests/differential/*.tp"))))
    for path in sources:
        rel = os.path.relpath(path, ROOT)
        yield "outline", slug(rel), read(rel)

    for name, domain, scene in world_pairs():
        data = domain if scene is None else domain + SEPARATOR + scene
        yield "world_native" if is_native(domain) else "world_thesis", name, data
        yield "plan", name, data
    world_files = sorted(glob.glob(os.path.join(ROOT, "tests/golden/world/*.*")))
    for path in world_files:
        if os.path.splitext(path)[1] in (".txt", ".tp", ".scene", ".domain", ".in"):
            rel = os.path.relpath(path, ROOT)
            data = read(rel)
            yield "world_native" if is_native(data) else "world_thesis", slug(rel), data

    for path in sorted(glob.glob(os.path.join(ROOT, "tests/golden/plancheck/plans/*.json"))):
        rel = os.path.relpath(path, ROOT)
        yield "plan_json", slug(rel), read(rel)

    for case, words in golden_commands():
        stmt, post, decl = option(words, "--stmt"), option(words, "--post"), option(words, "--decl")
        if stmt is None or post is None:
            continue
        parts = [stmt.encode(), post.encode()] + ([decl.encode()] if decl is not None else [])
        yield "wp_fragment", slug(case), SEPARATOR.join(parts)

    with tempfile.TemporaryDirectory() as folder:
        for description, path, _ in run_corpus.cases(folder):
            if not os.path.isfile(path):
                continue
            with open(path, "rb") as f:
                data = f.read(MAX_SEED)
            for target in ("outline", "world_thesis", "world_native", "plan_json"):
                yield target, "bad_" + slug(description), data
            yield "wp_fragment", "bad_" + slug(description), data + SEPARATOR + b"true"


def main():
    written = {}
    for target, name, data in seeds():
        folder = os.path.join(HERE, "corpus", target)
        os.makedirs(folder, exist_ok=True)
        prefix = "" if name.startswith("bad_") else "seed_"
        path = os.path.join(folder, prefix + name)
        if path in written and written[path] != data:  # two sources with one slug: keep both
            path += "_" + hashlib.sha1(data).hexdigest()[:8]
        written[path] = data
    for folder in glob.glob(os.path.join(HERE, "corpus", "*")):
        for old in glob.glob(os.path.join(folder, "seed_*")) + glob.glob(os.path.join(folder, "bad_*")):
            if old not in written:
                os.remove(old)
    for path, data in written.items():
        with open(path, "wb") as f:
            f.write(data)
    counts = {}
    for path in written:
        counts[os.path.basename(os.path.dirname(path))] = counts.get(os.path.basename(os.path.dirname(path)), 0) + 1
    for target in sorted(counts):
        print(f"{target}: {counts[target]} seeds")


if __name__ == "__main__":
    main()
