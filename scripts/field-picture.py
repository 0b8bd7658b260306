#!/usr/bin/env python3
"""A picture of a run's fields near the contact: von Mises stress on the deformed cell, the
rigid surface, and the dissipation of the last period, from a cell_NNNN.vtu and its
surface_NNNN.vtu (needs meshio and matplotlib; scripts/docs-images.sh makes a venv for it).

    field-picture.py RUN_DIR/vtk/cell_0001.vtu OUT.png [--depth 30]
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import meshio  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

p = argparse.ArgumentParser()
p.add_argument("cell")
p.add_argument("out")
p.add_argument("--depth", type=float, default=30.0, help="µm of the block shown above the face")
a = p.parse_args()
cell = meshio.read(a.cell)
surface = meshio.read(str(a.cell).replace("cell_", "surface_"))
quads = cell.cells_dict["quad"]
xy = cell.points[:, :2]
polys = xy[quads]
keep = polys[:, :, 1].min(axis=1) < polys[:, :, 1].min() + a.depth
fig, axes = plt.subplots(2, 1, figsize=(9, 5.2), sharex=True)
for ax, name, label, cmap in [
    (axes[0], "von_mises_mpa", "von Mises stress (MPa)", "viridis"),
    (axes[1], "dissipation_mj_m3", "dissipation over the last period (MJ/m³)", "inferno"),
]:
    values = cell.cell_data[name][0].ravel()
    pc = PolyCollection(polys[keep], array=values[keep], cmap=cmap, edgecolors="none")
    ax.add_collection(pc)
    s = surface.points
    ax.plot(s[:, 0], s[:, 1], "w-", lw=2.5)
    ax.plot(s[:, 0], s[:, 1], "k--", lw=1.0, label="rigid surface")
    ax.set_xlim(xy[:, 0].min(), xy[:, 0].max())
    ax.set_ylim(s[:, 1].min() - 1, polys[:, :, 1].min() + 0.8 * a.depth)
    ax.set_ylabel("y (µm)")
    fig.colorbar(pc, ax=ax, label=label)
axes[1].set_xlabel("x (µm)")
axes[0].set_title("rubber cell sliding over a rigid sine (deformed, near the contact)")
fig.tight_layout()
fig.savefig(a.out, dpi=110)
print(pathlib.Path(a.out))
