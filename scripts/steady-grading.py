#!/usr/bin/env python3
"""Markdown table of a scripts/steady-grading.sh run: per cell µ_force with 4, 8 (and, where
run, 16) layers a level below the face, the changes, the closures, the DOFs and the wall times.
Usage: python3 scripts/steady-grading.py OUT"""
import json
import sys
from pathlib import Path

out = Path(sys.argv[1])
runs = {}
for line in (out / "rows.txt").read_text().splitlines():
    r = line.split()
    if len(r) < 5:
        continue
    name, h, rc, _, layers = r[:5]
    s = out / f"{name}-{h}-L{layers}" / "summary.json"
    runs.setdefault((name, h), {})[int(layers)] = json.loads(s.read_text()) if rc == "0" and s.exists() else None
print("| cell | h (µm) | µ_force, 4 layers | 8 layers | change | 16 layers | change | closure 4 / 8 (/ 16) | DOFs 4 / 8 (/ 16) | wall 4 / 8 (/ 16) (s) |")
print("|---|---|---|---|---|---|---|---|---|---|")
for (name, h), by in runs.items():
    ladder = [(n, by[n]) for n in sorted(by)]
    if any(j is None for _, j in ladder) or 4 not in by or 8 not in by:
        print(f"| {name} | {h} | " + " | ".join("failed" if j is None else f"{j['mu_force']:.6f}" for _, j in ladder) + " |")
        continue
    mu = [j["mu_force"] for _, j in ladder]
    changes = [f"{100 * (b - a) / a:+.2f} %" for a, b in zip(mu, mu[1:])]
    cells = [f"{mu[0]:.6f}", f"{mu[1]:.6f}", changes[0]]
    cells += [f"{mu[2]:.6f}", changes[1]] if len(mu) > 2 else ["", ""]
    cells.append(" / ".join(f"{100 * j['closure_error']:+.2f}" for _, j in ladder) + " %")
    cells.append(" / ".join(str(j["dofs"]) for _, j in ladder))
    cells.append(" / ".join(f"{j['wall_s']:.1f}" for _, j in ladder))
    print(f"| {name} | {h} | " + " | ".join(cells) + " |")
