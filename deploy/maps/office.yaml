# An office floor as a SLAM map draws it (map_server YAML + PGM; docs/maps.md):
# `conav-sim plan --map deploy/maps/office.yaml --svg office.svg`.
# office.pgm is drawn by make_office.py: 32 m x 22 m, eight rooms on a corridor, 0.9 m doors.
name: office
image: office.pgm
mode: trinary
resolution: 0.05
origin: [-0.5, -0.5, 0.0]     # The image's bottom-left corner: 0.5 m of unknown round the walls.
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196            # map_saver's unknown shade, 205, stays unknown.
start: [2.0, 2.0, 0.0]        # The first room on the lower side,
goal: [28.0, 20.0, 0.0]       # to the last room on the upper side.
