# Generated geometry; units: metres, radians. See docs/scenarios.md.
# Walls are 1.2 m and crates 0.5 m tall: unclimbable (R2 allows |dz| <= 0.16 m) and above the
# body cylinder (z_m + 0.3 m).
name: fig1
description: >-
  The world of stairs of the paper's Fig. 1: a back plateau (start, a rod, a stepped block, a box) and a front plateau (three strips, a big cube, the goal) split by a trench (an infinitely deep hole), linked on the right by a staircase up to a landing with a pillar and a staircase down.
resolution: 0.02
bounds: {x: [-0.2, 10], y: [-2.2, 5.2]}
robot: {foot_length: 0.25, foot_width: 0.13}
patches:
  - {center: [3.2, 3.7], size: [6.4, 2.6], height: 0, name: back plateau}
  - {center: [1.2, 3.7], size: [0.04, 2.6], height: 0.05, name: rod}
  - {center: [2.4, 4.3], size: [0.4, 1.4], height: 0.08, name: block step 1}
  - {center: [2.8, 4.3], size: [0.4, 1.4], height: 0.16, name: block step 2}
  - {center: [3.4, 4.3], size: [0.8, 1.4], height: 0.24, name: block step 3}
  - {center: [4, 4.3], size: [0.4, 1.4], height: 0.16, name: block step 4}
  - {center: [4.4, 4.3], size: [0.4, 1.4], height: 0.08, name: block step 5}
  - {center: [5.2, 4.2], size: [0.6, 0.6], height: 0.8, name: box}
  - {center: [6.56, 4.1], size: [0.32, 1.8], height: 0.08, name: stair up 1}
  - {center: [6.88, 4.1], size: [0.32, 1.8], height: 0.16, name: stair up 2}
  - {center: [7.2, 4.1], size: [0.32, 1.8], height: 0.24, name: stair up 3}
  - {center: [7.52, 4.1], size: [0.32, 1.8], height: 0.32, name: stair up 4}
  - {center: [7.84, 4.1], size: [0.32, 1.8], height: 0.4, name: stair up 5}
  - {center: [8.9, 3.3], size: [1.8, 3.4], height: 0.48, name: landing}
  - {center: [9.35, 4.5], size: [0.5, 0.6], height: 2, name: pillar}
  - {center: [8.9, 1.44], size: [1.8, 0.32], height: 0.4, name: stair down 1}
  - {center: [8.9, 1.12], size: [1.8, 0.32], height: 0.32, name: stair down 2}
  - {center: [8.9, 0.8], size: [1.8, 0.32], height: 0.24, name: stair down 3}
  - {center: [8.9, 0.48], size: [1.8, 0.32], height: 0.16, name: stair down 4}
  - {center: [8.9, 0.16], size: [1.8, 0.32], height: 0.08, name: stair down 5}
  - {center: [5.9, 0.3], size: [7.8, 1.4], height: 0.08, name: front strip far}
  - {center: [5.9, -0.8], size: [7.8, 0.8], height: 0, name: front strip middle}
  - {center: [5.9, -1.6], size: [7.8, 0.8], height: 0, name: front strip near}
  - {center: [5.5, 0.5], size: [1, 1], height: 1, name: cube}
start: {left: [0.5, 3.8, 0], right: [0.5, 3.6, 0], swing: right}
goal: {center: [3.2, -1.4], radius: 0.5}
