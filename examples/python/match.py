"""Match two shapes with bilateral maps and print (and, with matplotlib, plot) the matches.

    python examples/python/match.py [A.off B.off] [--top 0.5] [--plot matches.png]

Without meshes it matches two TOSCA shapes from ../shared/data/tosca5k (cat0 and cat1).
Needs the module (README, Python); matplotlib is optional.
"""

import argparse
import os
import sys

import numpy as np

import bilateral_map as bm


def read_off(path):
    """A minimal OFF reader: vertex and face counts, coordinates, then polygons as fans."""
    with open(path) as f:
        words = [w for line in f for w in line.split("#")[0].split()]
    if not words or words[0] != "OFF":
        raise ValueError(f"{path}: not an OFF file")
    nv, nf = int(words[1]), int(words[2])
    at = 4
    vertices = np.array(words[at:at + 3 * nv], dtype=np.float64).reshape(nv, 3)
    at += 3 * nv
    faces = []
    for _ in range(nf):
        k = int(words[at])
        corners = [int(w) for w in words[at + 1:at + 1 + k]]
        faces += [[corners[0], corners[i], corners[i + 1]] for i in range(1, k - 1)]
        at += 1 + k
    return vertices, np.array(faces, dtype=np.int64)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    data = os.path.join(here, "..", "..", "..", "shared", "data", "tosca5k")
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("meshes", nargs="*", default=[os.path.join(data, "cat0.off"), os.path.join(data, "cat1.off")])
    parser.add_argument("--features", type=int, default=50)
    parser.add_argument("--top", type=float, default=0.5, help="fraction of the matches printed, best first")
    parser.add_argument("--plot", default="", help="draw the matches into this PNG (needs matplotlib)")
    args = parser.parse_args()
    if len(args.meshes) != 2:
        parser.error("give two meshes, A and B")

    options = bm.MapOptions.oriented()  # tells left from right (docs/conventions.md)
    shapes = []
    for path in args.meshes:
        vertices, faces = read_off(path)
        mesh = bm.Mesh(vertices, faces, non_manifold="drop_faces")
        fields = bm.farthest_point_fields(mesh, args.features)
        maps = bm.bilateral_maps(mesh, fields, options, threads=0)
        shapes.append((vertices, mesh, maps))
        print(f"{os.path.basename(path)}: {mesh.vertex_count} vertices, {mesh.face_count} faces, {len(maps)} maps", file=sys.stderr)

    matches = bm.vote_correspondence(shapes[0][2], shapes[1][2])
    shown = matches[: int(np.ceil(args.top * len(matches)))]
    print("a b votes")
    for a, b, votes in shown:
        print(a, b, votes)

    if args.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed: no plot (pip or apt: python3-matplotlib)", file=sys.stderr)
            return
        (va, _, _), (vb, _, _) = shapes
        offset = np.array([1.2 * (va[:, 0].max() - va[:, 0].min()), 0, 0])
        vb = vb - vb.mean(axis=0) + va.mean(axis=0) + offset
        figure = plt.figure(figsize=(10, 5))
        axes = figure.add_subplot(projection="3d")
        axes.scatter(*va[::7].T, s=0.5, c="0.7")
        axes.scatter(*vb[::7].T, s=0.5, c="0.7")
        for a, b, _ in shown:
            axes.plot(*np.stack([va[a], vb[b]]).T, lw=0.8)
        axes.set_axis_off()
        figure.savefig(args.plot, dpi=120, bbox_inches="tight")
        print(f"plot: {args.plot}", file=sys.stderr)


if __name__ == "__main__":
    main()
