name: climb_step
description: >-
  tests/pipeline/walk_test_util.hpp floorScenario(0.6) with the goal of WalkLoopSlow.ClimbsAStep.
resolution: 0.02
bounds: {x: [-2, 4], y: [-2, 2]}
robot: {foot_length: 0.25, foot_width: 0.13}
patches:
  - {center: [1, 0], size: [6, 4], height: 0, name: floor}
  - {center: [1.6, 0], size: [2.0, 4], height: 0.08, name: step}
start: {left: [0, 0.1, 0], right: [0, -0.1, 0], swing: right}
goal: {center: [1.4, 0], radius: 0.3}
