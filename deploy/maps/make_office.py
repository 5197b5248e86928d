#!/usr/bin/env python3
"""Draws deploy/maps/office.pgm: the office floor of office.yaml, as a SLAM map would show it.

32 m x 22 m at 0.05 m a cell (640 x 440), plus 0.5 m of unknown around the outer walls (as a
SLAM map ends where the laser stopped seeing). A corridor 2 m wide runs along the middle
(y = 10-12 m); four rooms of 8 m x 10 m on each side open onto it through 0.9 m doors; desks
and cabinets stand in the rooms; the corridor has a column and a bench. Walls are 0.15 m
(inner) and 0.2 m (outer). Shades as map_saver writes them: occupied 0, free 254, unknown 205.

Run from anywhere: python3 deploy/maps/make_office.py (rewrites office.pgm beside it).
"""
import os

RES = 0.05
MARGIN = 0.5  # Unknown beyond the outer walls (m).
W_M, H_M = 32.0, 22.0
FREE, WALL, UNKNOWN = 254, 0, 205

width = int(round((W_M + 2 * MARGIN) / RES))
height = int(round((H_M + 2 * MARGIN) / RES))
# cells[y][x], y = 0 the map's bottom (the image is written top row first).
cells = [[UNKNOWN] * width for _ in range(height)]


def fill(x0, y0, x1, y1, v):
    """Cells whose centres lie in [x0, x1] x [y0, y1] (floor metres, before the margin)."""
    for y in range(height):
        cy = (y + 0.5) * RES - MARGIN
        if not y0 <= cy <= y1:
            continue
        row = cells[y]
        for x in range(width):
            cx = (x + 0.5) * RES - MARGIN
            if x0 <= cx <= x1:
                row[x] = v


fill(0.0, 0.0, W_M, H_M, FREE)
# Outer walls, 0.2 m.
fill(0.0, 0.0, W_M, 0.2, WALL)
fill(0.0, H_M - 0.2, W_M, H_M, WALL)
fill(0.0, 0.0, 0.2, H_M, WALL)
fill(W_M - 0.2, 0.0, W_M, H_M, WALL)
# Corridor walls (y = 10 and y = 12), each with a 0.9 m door at every room's middle.
DOOR = 0.9
for y in (10.0, 12.0):
    fill(0.0, y - 0.075, W_M, y + 0.075, WALL)
    for room in range(4):
        mid = room * 8.0 + 4.0
        fill(mid - DOOR / 2, y - 0.2, mid + DOOR / 2, y + 0.2, FREE)
# Walls between the rooms, on both sides of the corridor.
for x in (8.0, 16.0, 24.0):
    fill(x - 0.075, 0.0, x + 0.075, 10.0, WALL)
    fill(x - 0.075, 12.0, x + 0.075, H_M, WALL)
# Furniture: desks 1.6 x 0.8 m in two rows a room, a cabinet against the back wall.
for room in range(4):
    x0 = room * 8.0
    for (y_desk, y_cab) in ((3.0, 0.2), (17.5, H_M - 0.8)):
        for dx in (1.2, 5.2):
            fill(x0 + dx, y_desk, x0 + dx + 1.6, y_desk + 0.8, WALL)
            fill(x0 + dx, y_desk + 3.0, x0 + dx + 1.6, y_desk + 3.8, WALL)
        fill(x0 + 3.2, y_cab, x0 + 4.8, y_cab + 0.6, WALL)
# The corridor's column and bench.
fill(11.8, 10.7, 12.2, 11.1, WALL)
fill(20.0, 11.55, 21.5, 11.925, WALL)

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "office.pgm")
with open(path, "wb") as f:
    f.write(b"P5\n# conav office floor, drawn by deploy/maps/make_office.py\n")
    f.write(b"%d %d\n255\n" % (width, height))
    for y in reversed(range(height)):
        f.write(bytes(cells[y]))
print("wrote %s: %d x %d cells" % (path, width, height))
