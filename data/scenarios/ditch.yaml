# Generated geometry; units: metres, radians. See docs/scenarios.md.
# Walls are 1.2 m and crates 0.5 m tall: unclimbable (R2 allows |dz| <= 0.16 m) and above the
# body cylinder (z_m + 0.3 m).
name: ditch
description: >-
  Ditch (paper Sec. 3.2.4, Fig. 7 and 12): left plateau (0 m), a ditch of three patches (far end -0.10 m, centre -0.20 m, near end -0.10 m) and the right plateau (0 m) with the goal. The centre is too low to be reached from a plateau; a brick wall closes the far end towards the right plateau and another the near end towards the left plateau, so the ditch is entered from the left into its far end and left from its near end to the right.
resolution: 0.02
bounds: {x: [-0.2, 5], y: [-2.3, 2.3]}
robot: {foot_length: 0.25, foot_width: 0.13}
patches:
  - {center: [0.8, 0], size: [1.6, 4.2], height: 0, name: left plateau}
  - {center: [4, 0], size: [1.6, 4.2], height: 0, name: right plateau}
  - {center: [2.4, 1.4], size: [1.6, 1.4], height: -0.1, name: ditch far end}
  - {center: [2.4, 0], size: [1.6, 1.4], height: -0.2, name: ditch centre}
  - {center: [2.4, -1.4], size: [1.6, 1.4], height: -0.1, name: ditch near end}
  - {center: [3.2, 1.23], size: [0.32, 1.74], height: 1.2, name: wall far}
  - {center: [1.6, -1.23], size: [0.32, 1.74], height: 1.2, name: wall near}
  - {center: [0.22, 1.88], size: [0.32, 0.32], height: 0.5, name: crate corner 1}
  - {center: [0.6, 1.88], size: [0.32, 0.32], height: 0.5, name: crate corner 2}
  - {center: [0.5, -1.2], size: [0.32, 0.32], height: 0.5, name: crate near 1}
  - {center: [0.9, -1.35], size: [0.32, 0.32], height: 0.5, name: crate near 2}
  - {center: [0.3, -1.75], size: [0.32, 0.32], height: 0.5, name: crate near 3}
  - {center: [1.84, 0.46], size: [0.32, 0.32], height: 0.3, name: dark crate}
  - {center: [3.6, 1.7], size: [0.32, 0.32], height: 0.5, name: crate right 1}
  - {center: [3.7, 1.3], size: [0.32, 0.32], height: 0.5, name: crate right 2}
  - {center: [3.6, 0.9], size: [0.32, 0.32], height: 0.5, name: crate right 3}
start: {left: [0.5, 1.4, 0], right: [0.5, 1.2, 0], swing: right}
goal: {center: [4.2, -1.4], radius: 0.5}
