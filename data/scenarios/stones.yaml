# Generated geometry (a fixed-seed script, docs/scenarios.md "Stones"); units: metres, radians.
# Stepping stones of 0.3 x 0.2 m over a bottomless pit, in four rows A-D 0.25 m apart (the nominal
# stance width ell; the paper's catalogue has lateral primitives of 0.2 and 0.3 m only). Columns
# every 0.22 m alternate between rows A, C (even columns) and B, D (odd): every step lands 0.22 m
# ahead of the other foot, which no forward primitive is (0.16 and 0.2 m; a sole on a stone has
# 0.025 m of play), so the planner must adjust footsteps off the catalogue (foothold_adjust).
# Stones A2 and B5 are missing: of the three pairs of adjacent rows only (C, D) is whole, and the
# robot must first shuffle about 0.27 m to its left on the start platform. Stone tops vary from -0.06 to
# +0.06 m about the platforms' 0. The first and last columns' stones reach over the platforms'
# edges (tops +0.06 m): a sole 0.125 m inside an edge cannot reach a stone beyond it.
name: stones
description: >-
  Stones (issue 15): stepping stones of 0.3 x 0.2 m over a bottomless pit, four rows 0.25 m apart, two stones missing, tops varying by up to 0.12 m; every step is 0.22 m, off the catalogue's primitives, so footsteps must be adjusted to land whole on a stone.
resolution: 0.02
bounds: {x: [-1.0, 3.8], y: [-0.7, 0.7]}
robot: {foot_length: 0.25, foot_width: 0.13}
patches:
  - {center: [-0.5, 0], size: [1.0, 1.2], height: 0, name: start platform}
  - {center: [3.11, 0], size: [1.18, 1.2], height: 0, name: goal platform}
  - {center: [0.05, -0.375], size: [0.3, 0.2], height: 0.06, name: stone A0}
  - {center: [0.05, 0.125], size: [0.3, 0.2], height: 0.06, name: stone C0}
  - {center: [0.27, -0.125], size: [0.3, 0.2], height: -0.04, name: stone B1}
  - {center: [0.27, 0.375], size: [0.3, 0.2], height: -0.06, name: stone D1}
  - {center: [0.49, 0.125], size: [0.3, 0.2], height: 0.02, name: stone C2}
  - {center: [0.71, -0.125], size: [0.3, 0.2], height: 0.04, name: stone B3}
  - {center: [0.71, 0.375], size: [0.3, 0.2], height: -0.06, name: stone D3}
  - {center: [0.93, -0.375], size: [0.3, 0.2], height: -0.04, name: stone A4}
  - {center: [0.93, 0.125], size: [0.3, 0.2], height: -0.04, name: stone C4}
  - {center: [1.15, 0.375], size: [0.3, 0.2], height: -0.06, name: stone D5}
  - {center: [1.37, -0.375], size: [0.3, 0.2], height: -0.06, name: stone A6}
  - {center: [1.37, 0.125], size: [0.3, 0.2], height: 0.06, name: stone C6}
  - {center: [1.59, -0.125], size: [0.3, 0.2], height: 0.04, name: stone B7}
  - {center: [1.59, 0.375], size: [0.3, 0.2], height: -0.04, name: stone D7}
  - {center: [1.81, -0.375], size: [0.3, 0.2], height: 0.06, name: stone A8}
  - {center: [1.81, 0.125], size: [0.3, 0.2], height: 0.04, name: stone C8}
  - {center: [2.03, -0.125], size: [0.3, 0.2], height: -0.02, name: stone B9}
  - {center: [2.03, 0.375], size: [0.3, 0.2], height: -0.04, name: stone D9}
  - {center: [2.25, -0.375], size: [0.3, 0.2], height: -0.06, name: stone A10}
  - {center: [2.25, 0.125], size: [0.3, 0.2], height: -0.02, name: stone C10}
  - {center: [2.47, -0.125], size: [0.3, 0.2], height: 0.06, name: stone B11}
  - {center: [2.47, 0.375], size: [0.3, 0.2], height: 0.06, name: stone D11}
start: {left: [-0.3, 0.1, 0], right: [-0.3, -0.1, 0], swing: right}
goal: {center: [3.2, 0.25], radius: 0.5}
