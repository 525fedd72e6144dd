# The robot profile of g1like, a Unitree-G1-like humanoid (docs/robot.md, "g1like").
model: g1like.xml
base: {body: body, joint: root}
feet:
  left: {geoms: [l_foot], sole: l_sole_center}
  right: {geoms: [r_foot], sole: r_sole_center}
frames: {pelvis: pelvis, torso: torso, head: head_camera}
camera: head_camera
joints:                      # [left, right]; the G1's legs are hip pitch, roll, yaw from the waist
  hip_yaw: [L_HIP_Y, R_HIP_Y]
  hip_roll: [L_HIP_R, R_HIP_R]
  hip_pitch: [L_HIP_P, R_HIP_P]
  knee: [L_KNEE_P, R_KNEE_P]
  ankle_pitch: [L_ANKLE_P, R_ANKLE_P]
  ankle_roll: [L_ANKLE_R, R_ANKLE_R]
  shoulder_roll: [L_SHOULDER_R, R_SHOULDER_R]
  waist: [WAIST_R, WAIST_P]
  neck_yaw: WAIST_Y           # no neck: gaze control turns the waist (and the head camera on the torso)
nominal_posture:
  L_HIP_P: -0.5
  R_HIP_P: -0.5
  L_KNEE_P: 1.0
  R_KNEE_P: 1.0
  L_ANKLE_P: -0.5
  R_ANKLE_P: -0.5
  L_ELBOW_P: 0.9
  R_ELBOW_P: 0.9
  L_SHOULDER_R: 0.05
  R_SHOULDER_R: -0.05
limits:
  torque: ctrlrange
  speed: none
body:                        # the planner's body model: its arms reach 0.2 m beside the torso
  radius: 0.32
  support_radius: 0.25
planner:                     # over the defaults scaled to its size (docs/robot.md)
  t_ss: 0.7
  t_ds: 0.4
