#!/usr/bin/env python3
"""Writes tests/reference/paper_scenes_preview.json from a scripts/regress-scenes.sh output
directory (its preview_<scene>/summary.json files):

    scripts/regress-scenes.sh target/release/hysfric out/regress
    scripts/paper-references.py out/regress > tests/reference/paper_scenes_preview.json
"""
import json
import pathlib
import subprocess
import sys

src = pathlib.Path(sys.argv[1])
commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
scenes = {}
for summary in sorted(src.glob("preview_*/summary.json")):
    s = json.loads(summary.read_text())
    name = summary.parent.name.removeprefix("preview_")
    scenes[name] = {
        "mu_force": s["mu_force"],
        "mu_energy": s["mu_energy"],
        "contact_fraction": s["contact_fraction"],
        "penetration_um": s["penetration_um"],
        **({"steady": s["steady"]} if "steady" in s else {"procedure": s["procedure"]}),
        "wall_s": round(s["wall_s"], 1),
    }
print(json.dumps({
    "what": "every shipped paper scene at preview resolution: µ_force, µ_energy, contact fraction, penetration",
    "source": f"regression record: hysfric at {commit} (scripts/regress-scenes.sh, one thread); not a verification reference",
    "command": "scripts/regress-scenes.sh target/release/hysfric out/regress && scripts/paper-references.py out/regress",
    "preview_set": "mesh.contact_size_um=1.0",
    "tolerance_relative": 1e-6,
    "tolerance_reason": "bit-identical on one machine for any thread count; room for another CPU's SIMD paths",
    "scenes": scenes,
}, indent=2, ensure_ascii=False))
