#!/usr/bin/env python3
"""Markdown table of a scripts/steady-cold.sh run: per cell and rung of the refinement ladder
µ_force, µ_energy, their closure, the change of µ_force from the previous rung, the face columns,
DOFs and wall time, and the finest rung against the small-strain spectral estimate.
Usage: python3 scripts/steady-ladder.py OUT"""
import json
import sys
from pathlib import Path

out = Path(sys.argv[1])
rows = [l.split() for l in (out / "rows.txt").read_text().splitlines() if len(l.split()) >= 3]
cells = {}
for name, h, rc, *_ in rows:
    s = out / f"{name}-{h}" / "summary.json"
    cells.setdefault(name, []).append((float(h), json.loads(s.read_text()) if rc == "0" and s.exists() else None))
print("| cell | h (µm) | µ_force | µ_energy | closure | change | face columns | DOFs | wall (s) | spectral µ | finest − spectral |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for name, runs in cells.items():
    runs.sort(reverse=True)
    sp_path = out / f"{name}-spectral" / "summary.json"
    spectral = json.loads(sp_path.read_text())["mu_spectral"] if sp_path.exists() else None
    previous = None
    for k, (h, j) in enumerate(runs):
        cell = name if k == 0 else ""
        if j is None:
            print(f"| {cell} | {h:g} | failed | | | | | | | | |")
            previous = None
            continue
        change = "" if previous is None else f"{100 * (j['mu_force'] - previous) / previous:+.2f} %"
        last = k == len(runs) - 1
        sp = f"{spectral:.5f}" if last and spectral else ""
        dev = f"{100 * (j['mu_force'] - spectral) / spectral:+.1f} %" if last and spectral else ""
        print(f"| {cell} | {h:g} | {j['mu_force']:.6f} | {j['mu_energy']:.6f} | {100 * j['closure_error']:+.2f} % | "
              f"{change} | {j['face_columns']} | {j['dofs']} | {j['wall_s']:.1f} | {sp} | {dev} |")
        previous = j["mu_force"]
