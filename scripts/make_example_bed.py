#!/usr/bin/env python3
"""Writes examples/drum-bed.dump: a small drum bed at three stages of mixing, as a LIGGGHTS dump.

The bed fills the lower half of a drum (radius 70 mm, width 35 mm, axis +y through the origin)
with 5 mm beads on a jittered lattice. Timestep 0 is segregated side by side (type 1 at x < 0,
type 2 at x > 0), timestep 50000 partly mixed near the split, timestep 100000 fully random. It is
example input for `drumix index`, not simulation output. Deterministic: rerun to regenerate.
"""
import math
import pathlib
import random

RADIUS, WIDTH, BEAD = 0.070, 0.035, 0.0025
rng = random.Random(2026)
spacing = 2.05 * BEAD
beads = []
n = int(RADIUS / spacing) + 1
for i in range(-n, n + 1):
    for j in range(int(WIDTH / spacing)):
        for k in range(-n, 1):
            x, y, z = i * spacing, (j + 0.5) * spacing, k * spacing
            x += rng.uniform(-0.02, 0.02) * BEAD
            z += rng.uniform(-0.02, 0.02) * BEAD
            if math.hypot(x, z) <= RADIUS - BEAD and y <= WIDTH - BEAD:
                beads.append((x, y, z))


def types_at(stage):
    types = []
    for x, _, _ in beads:
        segregated = 1 if x < 0 else 2
        if stage == 0:
            types.append(segregated)
        elif stage == 1:
            # Mixed within a band around the split that widens with time.
            mixed = rng.random() < math.exp(-abs(x) / 0.02)
            types.append(rng.choice((1, 2)) if mixed else segregated)
        else:
            types.append(rng.choice((1, 2)))
    return types


out = pathlib.Path(__file__).resolve().parent.parent / "examples" / "drum-bed.dump"
with out.open("w") as f:
    for stage, step in enumerate((0, 50000, 100000)):
        f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(beads)}\n")
        f.write(f"ITEM: BOX BOUNDS ff ff ff\n{-RADIUS} {RADIUS}\n0 {WIDTH}\n{-RADIUS} {RADIUS}\n")
        f.write("ITEM: ATOMS id type x y z radius\n")
        for idx, ((x, y, z), t) in enumerate(zip(beads, types_at(stage)), start=1):
            f.write(f"{idx} {t} {x:.6f} {y:.6f} {z:.6f} {BEAD}\n")
print(f"{out}: {len(beads)} beads, 3 timesteps")
