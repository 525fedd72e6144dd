name: rod_map
terrain: {map: ../data/scenarios/maps/rod.json}
patches:
  - {center: [0.0, 1.0], size: [0.3, 0.3], height: 0.2}
start: {left: [-0.3, 0.1, 0], right: [-0.3, -0.1, 0], swing: right}
goal: {center: [3.3, 0], radius: 0.5}
