#!/usr/bin/env python3
"""Writes a big synthetic point cloud (binary PCD, x y z rgb) for memory and speed measurements.

    scripts/make-big-cloud.py 20000000 /tmp/big.pcd

The points fill a 4 x 2 x 1 m box on a jittered grid, coloured by height; the same N always gives the same file.
"""
import array
import random
import sys


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    n = int(sys.argv[1])
    if n <= 0:
        print("make-big-cloud: N must be positive", file=sys.stderr)
        return 2
    header = (
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\n"
        f"COUNT 1 1 1 1\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA binary\n"
    )
    rng = random.Random(1)
    side = max(1, round((n / 8) ** (1 / 3)))
    with open(sys.argv[2], "wb") as out:
        out.write(header.encode("ascii"))
        chunk = 1 << 20
        for start in range(0, n, chunk):
            floats = array.array("f")
            colours = array.array("I")
            for i in range(start, min(n, start + chunk)):
                x = (i % (4 * side)) / side + rng.random() * 0.001
                y = ((i // (4 * side)) % (2 * side)) / side
                z = (i // (8 * side * side)) / side
                floats.extend((x, y, z))
                level = min(255, int(z * 255))
                colours.append((level << 16) | ((255 - level) << 8) | 64)
            record = array.array("I")
            as_ints = array.array("I", floats.tobytes())
            for k in range(len(colours)):
                record.extend((as_ints[3 * k], as_ints[3 * k + 1], as_ints[3 * k + 2], colours[k]))
            out.write(record.tobytes())
    return 0


if __name__ == "__main__":
    sys.exit(main())
