#!/usr/bin/env python3
"""Markdown table and log-log SVG of a scripts/scale.sh run: per solver and mesh the DOFs, the
assembly, factorisation and solve times of the last Newton solve, the whole run's wall time and
its peak resident memory. Writes OUT/scale.md and OUT/scale.svg (no plotting library needed).
Usage: python3 scripts/scale-plot.py OUT"""
import csv
import math
import sys
from pathlib import Path

out = Path(sys.argv[1])
rows = [r for r in csv.DictReader((out / "scale.csv").open()) if r["dofs"]]
lines = ["| solver | h (µm) | DOFs | Newton | assembly (s) | factorisation (s) | solve (s) | wall (s) | peak (MiB) |",
         "|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    dofs = f"{int(r['dofs']):,}".replace(",", " ")
    lines.append(f"| {r['solver']} | {r['h_um']} | {dofs} | {r['newton']} | {float(r['assembly_s']):.3g} | "
                 f"{float(r['factorisation_s']):.3g} | {float(r['solve_s']):.3g} | {float(r['wall_s']):.3g} | {r['peak_mib']} |")
(out / "scale.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))

# Series: assembly (one per mesh, from the LDLT runs), each solver's factorisations + solves,
# and each run's peak memory on a second panel.
series = {}
for r in rows:
    n = int(r["dofs"])
    if r["solver"] == "FaerLdlt":
        series.setdefault("assembly", []).append((n, float(r["assembly_s"])))
    t = float(r["factorisation_s"]) + float(r["solve_s"])
    series.setdefault(f"{r['solver']} factorise + solve", []).append((n, t))
memory = {}
for r in rows:
    memory.setdefault(r["solver"], []).append((int(r["dofs"]), float(r["peak_mib"])))
colours = ["#222222", "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"]


def panel(x0, title, data, ylabel):
    w, h, m = 420, 300, 55
    xs = [p[0] for s in data.values() for p in s]
    ys = [p[1] for s in data.values() for p in s if p[1] > 0]
    lx0, lx1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
    ly0, ly1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    px = lambda v: x0 + m + (math.log10(v) - lx0) / (lx1 - lx0) * (w - m - 10)
    py = lambda v: 20 + (ly1 - math.log10(v)) / (ly1 - ly0) * (h - 60)
    svg = [f'<text x="{x0 + w / 2}" y="14" text-anchor="middle" font-size="13">{title}</text>']
    for d in range(lx0, lx1 + 1):
        svg.append(f'<line x1="{px(10 ** d):.1f}" y1="20" x2="{px(10 ** d):.1f}" y2="{h - 40}" stroke="#ddd"/>')
        svg.append(f'<text x="{px(10 ** d):.1f}" y="{h - 26}" text-anchor="middle" font-size="11">1e{d}</text>')
    for d in range(ly0, ly1 + 1):
        svg.append(f'<line x1="{x0 + m}" y1="{py(10 ** d):.1f}" x2="{x0 + w - 10}" y2="{py(10 ** d):.1f}" stroke="#ddd"/>')
        svg.append(f'<text x="{x0 + m - 4}" y="{py(10 ** d) + 4:.1f}" text-anchor="end" font-size="11">1e{d}</text>')
    svg.append(f'<text x="{x0 + w / 2}" y="{h - 8}" text-anchor="middle" font-size="11">unknowns</text>')
    svg.append(f'<text x="{x0 + 12}" y="{h / 2}" font-size="11" transform="rotate(-90 {x0 + 12} {h / 2})" '
               f'text-anchor="middle">{ylabel}</text>')
    for k, (name, pts) in enumerate(data.items()):
        pts = sorted(p for p in pts if p[1] > 0)
        c = colours[k % len(colours)]
        path = " ".join(f"{px(a):.1f},{py(b):.1f}" for a, b in pts)
        svg.append(f'<polyline points="{path}" fill="none" stroke="{c}" stroke-width="1.5"/>')
        svg += [f'<circle cx="{px(a):.1f}" cy="{py(b):.1f}" r="2.5" fill="{c}"/>' for a, b in pts]
        svg.append(f'<text x="{x0 + m + 6}" y="{34 + 14 * k}" font-size="11" fill="{c}">{name}</text>')
    return svg


body = panel(0, "seconds in the run (2–3 Newton iterations)", series, "seconds") + \
    panel(440, "peak resident memory of the run (MiB)", memory, "MiB")
svg = ['<svg xmlns="http://www.w3.org/2000/svg" width="880" height="300" font-family="sans-serif">',
       '<rect width="880" height="300" fill="white"/>'] + body + ["</svg>"]
(out / "scale.svg").write_text("\n".join(svg) + "\n")
