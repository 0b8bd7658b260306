#!/usr/bin/env python3
"""Compares the summary.json files of two regress-scenes.sh output directories.

    scripts/compare-summaries.py BEFORE AFTER [--ignore KEY ...]

Timings (wall_s, timings.*) are left out. Every other number must agree bit for bit; a
difference is printed with its relative size. Exit code 1 when any summary differs.
"""
import json
import pathlib
import sys

TIMING = {"wall_s", "timings", "wall_time_s"}


def flatten(value, prefix=""):
    if isinstance(value, dict):
        for k, v in value.items():
            if k in TIMING:
                continue
            yield from flatten(v, f"{prefix}{k}.")
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from flatten(v, f"{prefix}{i}.")
    else:
        yield prefix.rstrip("."), value


def main():
    args = sys.argv[1:]
    ignore = set()
    if "--ignore" in args:
        i = args.index("--ignore")
        ignore = set(args[i + 1:])
        args = args[:i]
    before, after = map(pathlib.Path, args)
    differing = 0
    for b in sorted(before.glob("*/summary.json")):
        name = b.parent.name
        a = after / name / "summary.json"
        if not a.exists():
            print(f"MISSING {name}")
            differing += 1
            continue
        fb = dict(flatten(json.loads(b.read_text())))
        fa = dict(flatten(json.loads(a.read_text())))
        diffs = []
        for k in sorted(set(fb) | set(fa)):
            if k in ignore or k.split(".")[0] in ignore:
                continue
            vb, va = fb.get(k), fa.get(k)
            if vb != va:
                if isinstance(vb, (int, float)) and isinstance(va, (int, float)) and vb != 0:
                    diffs.append(f"{k}: {vb} -> {va} ({(va - vb) / abs(vb):+.2e})")
                else:
                    diffs.append(f"{k}: {vb} -> {va}")
        if diffs:
            differing += 1
            print(f"DIFF {name}")
            for d in diffs:
                print(f"     {d}")
        else:
            print(f"same {name}")
    sys.exit(1 if differing else 0)


if __name__ == "__main__":
    main()
