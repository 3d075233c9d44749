#!/usr/bin/env python3
"""Write a synthetic warehouse floor as a ROS map_server map (PGM P5 + YAML).

usage: bench/ros_floor.py SIDE_M CELL_M STEM
A SIDE_M x SIDE_M floor with 0.1 m outer walls and unknown space outside; from 10 m up a
4 m band of offices along the top (4 m rooms, 1.2 m doors); rack rows 0.8 m deep every
2.8 m (2 m aisles), 2.5 m clear at both ends. Writes STEM.pgm and STEM.yaml.
"""
import sys


def main():
    side, res, stem = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
    w = h = round(side / res)
    px = bytearray([205]) * (w * h)

    def rect(x0, y0, x1, y1, v):
        xa, xb = max(0, round(x0 / res)), min(w, round(x1 / res))
        for y in range(max(0, round(y0 / res)), min(h, round(y1 / res))):
            px[y * w + xa:y * w + xb] = bytes([v]) * max(0, xb - xa)

    rect(0.3, 0.3, side - 0.3, side - 0.3, 0)
    rect(0.4, 0.4, side - 0.4, side - 0.4, 254)
    y0 = 1.5
    if side >= 10:
        rect(0.4, 4.4, side - 0.4, 4.5, 0)
        x = 4.4
        while x < side - 1:
            rect(x, 0.4, x + 0.1, 4.4, 0)
            x += 4.0
        x = 2.4
        while x < side - 1:
            rect(x - 0.6, 4.35, x + 0.6, 4.55, 254)
            x += 4.0
        y0 = 6.5
    y = y0
    while y + 0.8 < side - 2:
        rect(2.5, y, side - 2.5, y + 0.8, 0)
        y += 2.8
    name = stem.rsplit('/', 1)[-1]
    with open(stem + '.pgm', 'wb') as f:
        f.write(b'P5\n%d %d\n255\n' % (w, h) + bytes(px))
    with open(stem + '.yaml', 'w') as f:
        f.write('image: %s.pgm\nresolution: %g\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n'
                'occupied_thresh: 0.65\nfree_thresh: 0.196\n' % (name, res))


if __name__ == '__main__':
    main()
