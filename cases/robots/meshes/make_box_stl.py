#!/usr/bin/env python3
"""Writes box_0.4x0.1x0.1.stl: an ASCII STL of a box of full extents 0.4 x 0.1 x 0.1 m
centred on the origin (12 outward-facing triangles). Run from this folder."""

HX, HY, HZ = 0.2, 0.05, 0.05


def corner(i):
    return ((HX if i & 1 else -HX), (HY if i & 2 else -HY), (HZ if i & 4 else -HZ))


# Each face as 4 corner indices, counter-clockwise seen from outside, with its normal.
FACES = [
    ((0, 2, 3, 1), (0, 0, -1)),
    ((4, 5, 7, 6), (0, 0, 1)),
    ((0, 1, 5, 4), (0, -1, 0)),
    ((2, 6, 7, 3), (0, 1, 0)),
    ((0, 4, 6, 2), (-1, 0, 0)),
    ((1, 3, 7, 5), (1, 0, 0)),
]


def main():
    lines = ["solid box_0.4x0.1x0.1"]
    for (a, b, c, d), n in FACES:
        for tri in ((a, b, c), (a, c, d)):
            lines.append("  facet normal %g %g %g" % n)
            lines.append("    outer loop")
            for v in tri:
                lines.append("      vertex %g %g %g" % corner(v))
            lines.append("    endloop")
            lines.append("  endfacet")
    lines.append("endsolid box_0.4x0.1x0.1")
    with open("box_0.4x0.1x0.1.stl", "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
