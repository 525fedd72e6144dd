# Generated geometry; units: metres, radians. See docs/scenarios.md.
# Walls are 1.2 m and crates 0.5 m tall: unclimbable (R2 allows |dz| <= 0.16 m) and above the
# body cylinder (z_m + 0.3 m).
name: rod
description: >-
  Rod (paper Sec. 3.2.4, Fig. 7 left): a thin rod (0.04 m wide, 0.05 m high) across the whole floor must be stepped over, then a staircase of three 0.4 m treads (0.08, 0.16, 0.08 m) climbed and descended to reach the goal. Crates lie off the straight path.
resolution: 0.02
bounds: {x: [-1.2, 4.6], y: [-2.2, 2.2]}
robot: {foot_length: 0.25, foot_width: 0.13}
patches:
  - {center: [1.7, 0], size: [5.4, 4], height: 0, name: floor}
  - {center: [0.6, 0], size: [0.04, 4], height: 0.05, name: rod}
  - {center: [1.4, 0], size: [0.4, 4], height: 0.08, name: tread 1}
  - {center: [1.8, 0], size: [0.4, 4], height: 0.16, name: tread 2}
  - {center: [2.2, 0], size: [0.4, 4], height: 0.08, name: tread 3}
  - {center: [-0.5, -1.3], size: [1e300, 0.32], height: 0.5, name: crate near 1}
  - {center: [-0.1, -1.5], size: [0.32, 0.32], height: 0.5, name: crate near 2}
  - {center: [3.3, 0.92], size: [0.32, 0.32], height: 0.6, name: white box}
  - {center: [3.9, 1.5], size: [0.32, 0.32], height: 0.5, name: crate far}
  - {center: [3.6, -1.2], size: [0.32, 0.32], height: 0.5, name: dark crate}
start: {left: [-0.3, 0.1, 0], right: [-0.3, -0.1, 0], swing: right}
goal: {center: [3.3, 0], radius: 0.5}
