# Generated geometry; units: metres, radians. See docs/scenarios.md.
# Walls are 1.2 m and crates 0.5 m tall: unclimbable (R2 allows |dz| <= 0.16 m) and above the
# body cylinder (z_m + 0.3 m).
name: corridor
description: >-
  Corridor (paper Sec. 3.2.4, Fig. 7 and 13): the robot starts at the closed end of a 1 m wide dead-end corridor, walks out of it past crates, crosses a staircase (0.08, 0.16, 0.08 m treads, 0.7 m deep, side rails, crates on it) and turns into the room of the goal.
resolution: 0.02
bounds: {x: [-0.2, 7.2], y: [-0.2, 9.2]}
ground: 0
robot: {foot_length: 0.25, foot_width: 0.13}
patches:
  - {center: [3.5, -0.1], size: [7.4, 0.2], height: 1.2, name: outer wall south}
  - {center: [3.5, 9.1], size: [7.4, 0.2], height: 1.2, name: outer wall north}
  - {center: [-0.1, 4.5], size: [0.2, 9], height: 1.2, name: outer wall west}
  - {center: [7.1, 4.5], size: [0.2, 9], height: 1.2, name: outer wall east}
  - {center: [2.28, 4.5], size: [0.16, 9], height: 1.2, name: long wall}
  - {center: [3.44, 8], size: [0.16, 2], height: 1.2, name: corridor wall}
  - {center: [5.5, 6.28], size: [3, 0.16], height: 1.2, name: middle wall}
  - {center: [2.48, 2.38], size: [0.24, 0.16], height: 1.2, name: goal room wall}
  - {center: [3.6, 6.84], size: [0.32, 0.32], height: 0.5, name: dark crate 1}
  - {center: [3.6, 6.5], size: [0.32, 0.32], height: 0.5, name: dark crate 2}
  - {center: [3.26, 6.62], size: [0.32, 0.32], height: 0.5, name: dark crate 3}
  - {center: [3.8, 6.1], size: [0.32, 0.32], height: 0.5, name: dark crate 4}
  - {center: [4, 3.15], size: [2, 0.7], height: 0.08, name: stair tread 1}
  - {center: [4, 2.45], size: [2, 0.7], height: 0.16, name: stair tread 2}
  - {center: [4, 1.75], size: [2, 0.7], height: 0.08, name: stair tread 3}
  - {center: [2.92, 2.45], size: [0.16, 2.1], height: 0.5, name: stair rail west}
  - {center: [5.08, 2.45], size: [0.16, 2.1], height: 0.5, name: stair rail east}
  - {center: [2.64, 3.2], size: [0.28, 0.28], height: 0.5, name: crate rail 1}
  - {center: [2.64, 2.86], size: [0.28, 0.28], height: 0.5, name: crate rail 2}
  - {center: [2.64, 2.52], size: [0.28, 0.28], height: 0.5, name: crate rail 3}
  - {center: [3.3, 2.84], size: [0.32, 0.32], height: 0.66, name: stair crate 1}
  - {center: [4.64, 2.84], size: [0.32, 0.32], height: 0.66, name: stair crate 2}
  - {center: [4.44, 1.76], size: [0.32, 0.32], height: 0.58, name: stair crate 3}
  - {center: [5.56, 3.4], size: [0.32, 0.32], height: 0.5, name: dark crate east}
  - {center: [3.9, 1.06], size: [0.32, 0.32], height: 0.5, name: crate south 1}
  - {center: [3.6, 0.66], size: [0.32, 0.32], height: 0.5, name: crate south 2}
  - {center: [3.96, 0.3], size: [0.32, 0.32], height: 0.5, name: crate south 3}
start: {left: [2.96, 8.5, -1.571], right: [2.76, 8.5, -1.571], swing: right}
goal: {center: [2.84, 0.6], radius: 0.5}
