# Rod (rod.yaml) as an imported world: its ground is the elevation map maps/rod.json (+
# maps/rod.elevation.npy), Rod's rasterised map written by
#   wos show data/scenarios/rod.yaml -o rod.png --map-out data/scenarios/maps/rod.json
# Same start and goal as Rod. The planner plans on the map, the simulator walks boxes of its cells
# (docs/scenario-format.md "A world from an elevation map", docs/simulation.md "Worlds from maps").
name: rod_map
description: >-
  Rod (paper Sec. 3.2.4) imported as an elevation map: the rod, the three treads and the crates
  of rod.yaml rasterised at 0.02 m; no patches. Holes around the floor as in Rod.
terrain: {map: maps/rod.json}
robot: {foot_length: 0.25, foot_width: 0.13}
start: {left: [-0.3, 0.1, 0], right: [-0.3, -0.1, 0], swing: right}
goal: {center: [3.3, 0], radius: 0.5}
