#!/usr/bin/env python3
"""Markdown table of a scripts/steady-table3.sh run: per cell µ_force / µ_energy at h and h/2,
the change under refinement, the closure, elements across the narrowest contact and the wall
time of each run.  Usage: python3 scripts/steady-table.py OUT"""
import json
import sys
from pathlib import Path

out = Path(sys.argv[1])
rows = [l.split() for l in (out / "rows.txt").read_text().splitlines() if len(l.split()) >= 3]
cells = {}
for r in rows:
    name, h, rc = r[0], r[1], r[2]
    s = out / f"{name}-{h}" / "summary.json"
    cells.setdefault(name, []).append((float(h), json.loads(s.read_text()) if rc == "0" and s.exists() else None))
print("| cell | h (µm) | µ_force | µ_energy | closure | elements across | wall (s) | h/2: µ_force | change | closure | elements | wall (s) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for name, runs in cells.items():
    runs.sort(reverse=True)
    line = [name]
    first = None
    for h, j in runs:
        if j is None:
            line += [f"{h:g}", "failed", "", "", "", ""] if first is None else ["failed", "", "", "", ""]
            continue
        if first is None:
            first = j["mu_force"]
            line += [f"{h:g}", f"{j['mu_force']:.5f}", f"{j['mu_energy']:.5f}", f"{100 * j['closure_error']:+.2f} %",
                     f"{j['elements_per_contact']:.0f}", f"{j['wall_s']:.1f}"]
        else:
            line += [f"{j['mu_force']:.5f}", f"{100 * (j['mu_force'] - first) / first:+.2f} %",
                     f"{100 * j['closure_error']:+.2f} %", f"{j['elements_per_contact']:.0f}", f"{j['wall_s']:.1f}"]
    print("| " + " | ".join(line) + " |")
