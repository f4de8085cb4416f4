#!/usr/bin/env python3
"""Picks the shipped feature points of data/features/ (hooves, nose, tail, ears) as extreme
vertices of each model in its own body frame, then writes one feature file per model.

Body frame per model (read off side views of the files; FRAMES below): `front` points from tail
to head, `up` from hooves to back, `left` = front × up. With u, f, l the coordinates along them
and r_u the height range:
  hooves (front-left, front-right, hind-left, hind-right): among vertices below 15 % of the height,
    split into front/hind halves at the median f of those vertices and left/right at l = 0,
    the lowest vertex of each quarter;
  nose: the largest f;
  tail: the smallest f among vertices above half the height;
  ears (left, right): the highest vertex with f in the front 20 % of the length, per side.
Every model's file lists the same features in the same order, so any two files correspond.
The picks were checked on pictures (docs/morph.md). Usage: /usr/bin/python3 pick_features.py
[MODELS_DIR] (default ../shared/models relative to the repository)."""
import os
import sys

import numpy as np

# Model → (front axis, up axis) as signed unit vectors in the file's coordinates.
FRAMES = {
    "horse": ((0, 1, 0), (0, 0, 1)),
    "camel": ((0, 0, 1), (0, 1, 0)),
    "cow": ((1, 0, 0), (0, 1, 0)),
}
LABELS = ["front-left hoof", "front-right hoof", "hind-left hoof", "hind-right hoof", "nose",
          "tail", "left ear", "right ear"]


def load_obj_vertices(path):
    return np.array([[float(x) for x in line.split()[1:4]]
                     for line in open(path) if line.startswith("v ")])


def pick(V, front, up):
    front, up = np.asarray(front, float), np.asarray(up, float)
    left = np.cross(front, up)
    c = V - V.mean(axis=0)
    f, u, l = c @ front, c @ up, c @ left
    low = np.where(u < u.min() + 0.15 * (u.max() - u.min()))[0]
    mid = np.median(f[low])
    picks = []
    for is_front in (True, False):
        for is_left in (True, False):
            q = low[((f[low] > mid) == is_front) & ((l[low] > 0) == is_left)]
            picks.append(int(q[np.argmin(u[q])]))
    picks.append(int(np.argmax(f)))
    high = np.where(u > u.min() + 0.5 * (u.max() - u.min()))[0]
    picks.append(int(high[np.argmin(f[high])]))
    head = np.where(f > f.max() - 0.2 * (f.max() - f.min()))[0]
    for is_left in (True, False):
        q = head[(l[head] > 0) == is_left]
        picks.append(int(q[np.argmax(u[q])]))
    return picks


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    models = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "..", "shared",
                                                                  "models")
    for name, (front, up) in FRAMES.items():
        V = load_obj_vertices(os.path.join(models, name + ".obj"))
        picks = pick(V, front, up)
        with open(os.path.join(here, name + ".txt"), "w") as out:
            out.write(f"# {name}.obj: features picked by data/features/pick_features.py "
                      f"(front {front}, up {up})\n")
            for label, v in zip(LABELS, picks):
                out.write(f"v {v}  # {label}\n")
        print(name, picks)


if __name__ == "__main__":
    main()
