# The Maze (data/scenarios/maze.yaml) made dynamic in the spirit of the paper's Sec. 4.5,
# Fig. 16-17: scripted moving obstacles (see docs/scenarios.md). Units: metres, radians,
# seconds from the start of the walk. The times are a first guess for the on-line loop.
name: maze_dynamic
description: >-
  Dynamic Maze (paper Sec. 4.5, Fig. 16-17): the Maze with scripted moving obstacles. At 5 s a 1.2 m gate closes the mouth of the left channel (the shorter route the planner prefers), forcing the robot back to the right route; late in the walk a 0.5 m crate resting by the right channel wall slides in front of the goal, forcing a last detour. Otherwise as maze.yaml: Maze (paper Sec. 3.2.4, Fig. 7): a walled maze. A V-shaped wall in front of the start forces a choice between two routes, each over a staircase (0.08, 0.16, 0.08 m treads, 0.6 m deep). The left route (robot's view, +x) is shorter; the right one has an extra baffle wall.
resolution: 0.02
bounds: {x: [-4.2, 4.2], y: [-0.2, 10.2]}
ground: 0
robot: {foot_length: 0.25, foot_width: 0.13}
patches:
  - {center: [0, -0.1], size: [8.4, 0.2], height: 1.2, name: outer wall south}
  - {center: [0, 10.1], size: [8.4, 0.2], height: 1.2, name: outer wall north}
  - {center: [-4.1, 5], size: [0.2, 10], height: 1.2, name: outer wall west}
  - {center: [4.1, 5], size: [0.2, 10], height: 1.2, name: outer wall east}
  - {center: [0.6, 7.2], size: [1.7, 0.16], yaw: 0.785, height: 1.2, name: V wall left arm}
  - {center: [-0.6, 7.2], size: [1.7, 0.16], yaw: -0.785, height: 1.2, name: V wall right arm}
  - {center: [0, 5.15], size: [0.16, 3.1], height: 1.2, name: divider}
  - {center: [2.68, 3.2], size: [0.16, 6.4], height: 1.2, name: left channel wall}
  - {center: [-2.68, 3.2], size: [0.16, 6.4], height: 1.2, name: right channel wall}
  - {center: [-0.94, 6.02], size: [1.72, 0.16], height: 1.2, name: right baffle}
  - {center: [1.34, 5.3], size: [2.52, 0.6], height: 0.08, name: left stair tread 1}
  - {center: [1.34, 4.7], size: [2.52, 0.6], height: 0.16, name: left stair tread 2}
  - {center: [1.34, 4.1], size: [2.52, 0.6], height: 0.08, name: left stair tread 3}
  - {center: [-1.34, 5.1], size: [2.52, 0.6], height: 0.08, name: right stair tread 1}
  - {center: [-1.34, 4.5], size: [2.52, 0.6], height: 0.16, name: right stair tread 2}
  - {center: [-1.34, 3.9], size: [2.52, 0.6], height: 0.08, name: right stair tread 3}
  - {center: [2.28, 8.4], size: [0.16, 1.2], height: 1.2, name: left wall near start}
  - {center: [-2.28, 8.4], size: [0.16, 1.2], height: 1.2, name: right wall near start}
  - {center: [0.2, 3.4], size: [0.32, 0.32], height: 0.5, name: crate centre 1}
  - {center: [-0.2, 3.4], size: [0.32, 0.32], height: 0.5, name: crate centre 2}
  - {center: [0, 3.05], size: [0.32, 0.32], height: 0.5, name: crate centre 3}
  - {center: [0.5, 5.1], size: [0.32, 0.32], height: 0.58, name: stair crate left}
  - {center: [-0.5, 4.9], size: [0.32, 0.32], height: 0.58, name: stair crate right}
  - {center: [3.2, 1.6], size: [0.32, 0.32], height: 0.5, name: crate left 1}
  - {center: [-3.2, 1.6], size: [0.32, 0.32], height: 0.5, name: crate right 1}
  - {center: [3.4, 7], size: [0.32, 0.32], height: 0.5, name: crate left 2}
  - {center: [-3.4, 7], size: [0.32, 0.32], height: 0.5, name: crate right 2}
  - {center: [-2, 0.6], size: [0.32, 0.32], height: 0.5, name: crate near goal 1}
  - {center: [-2.4, 0.4], size: [0.32, 0.32], height: 0.5, name: crate near goal 2}
start: {left: [0.1, 9.2, -1.571], right: [-0.1, 9.2, -1.571], swing: right}
goal: {center: [0, 0.8], radius: 0.5}
moving_obstacles:
  # Fig. 16, third snapshot: the plan through the left channel is invalidated by an obstacle
  # placed in front of the robot. A wall across the channel mouth, between the divider (x = 0.08)
  # and the left channel wall (x = 2.6), above the first tread (y 5.0-5.6).
  - patch: {center: [1.34, 6.2], size: [2.52, 0.2], height: 1.2, name: left channel gate}
    appear_at: 5.0
  # Fig. 16, sixth snapshot: another obstacle placed in front of the robot right before the goal.
  # It rests against the right channel wall from the start and slides 1.6 m towards the goal's
  # approach (y = 1.5; its near edge 4 cm from the goal disc).
  - patch: {center: [-2.1, 1.5], size: [0.92, 0.32], height: 0.5, name: sliding crate}
    path:
      - {t: 38.0, center: [-2.1, 1.5]}
      - {t: 42.0, center: [-0.5, 1.5]}
