# Generated geometry; units: metres, radians. See docs/scenarios.md.
# Walls are 1.2 m and crates 0.5 m tall: unclimbable (R2 allows |dz| <= 0.16 m) and above the
# body cylinder (z_m + 0.3 m).
name: spacious
description: >-
  Spacious (paper Sec. 3.2.4, Fig. 7 right and Fig. 9): a large room; the goal lies straight ahead beyond a staircase (0.08, 0.16, 0.08 m treads, 0.7 m deep, side rails), which can also be walked around on flat ground. A wall stands on the robot's left at the start.
resolution: 0.02
bounds: {x: [-3.2, 3.2], y: [-0.2, 8.2]}
ground: 0
robot: {foot_length: 0.25, foot_width: 0.13}
patches:
  - {center: [0, -0.1], size: [6.4, 0.2], height: 1.2, name: outer wall south}
  - {center: [0, 8.1], size: [6.4, 0.2], height: 1.2, name: outer wall north}
  - {center: [-3.1, 4], size: [0.2, 8], height: 1.2, name: outer wall west}
  - {center: [3.1, 4], size: [0.2, 8], height: 1.2, name: outer wall east}
  - {center: [0.88, 7], size: [0.16, 2], height: 1.2, name: wall left of start}
  - {center: [2.25, 5.28], size: [1.5, 0.16], height: 1.2, name: wall east}
  - {center: [0.9, 5.7], size: [0.32, 0.32], height: 0.5, name: dark crate 1}
  - {center: [1.2, 5.5], size: [0.32, 0.32], height: 0.5, name: dark crate 2}
  - {center: [0.6, 5.45], size: [0.32, 0.32], height: 0.5, name: dark crate 3}
  - {center: [0, 3.85], size: [2, 0.7], height: 0.08, name: stair tread 1}
  - {center: [0, 3.15], size: [2, 0.7], height: 0.16, name: stair tread 2}
  - {center: [0, 2.45], size: [2, 0.7], height: 0.08, name: stair tread 3}
  - {center: [-1.08, 3.15], size: [0.16, 2.1], height: 0.5, name: stair rail west}
  - {center: [1.08, 3.15], size: [0.16, 2.1], height: 0.5, name: stair rail east}
  - {center: [-1.8, 7.3], size: [0.32, 0.32], height: 0.5, name: crate nw 1}
  - {center: [-2.2, 7], size: [0.32, 0.32], height: 0.5, name: crate nw 2}
  - {center: [-1.6, 6.9], size: [0.32, 0.32], height: 0.5, name: crate nw 3}
  - {center: [2.5, 4.6], size: [0.32, 0.32], height: 0.5, name: dark crate east}
  - {center: [1.5, 0.9], size: [0.32, 0.32], height: 0.5, name: crate se 1}
  - {center: [1.3, 0.5], size: [0.32, 0.32], height: 0.5, name: crate se 2}
  - {center: [1.7, 0.3], size: [0.32, 0.32], height: 0.5, name: crate se 3}
start: {left: [0.1, 7.4, -1.571], right: [-0.1, 7.4, -1.571], swing: right}
goal: {center: [-0.4, 0.9], radius: 0.5}
