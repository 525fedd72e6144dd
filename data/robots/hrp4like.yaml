# The robot profile of hrp4like, wos's HRP-4-like humanoid (docs/robot.md, "Robot profiles").
# A profile says what wos must know about a robot that its model file does not say in a way wos
# can read; the model file itself stays as it is. Units: metres, radians, newton-metres.
model: hrp4like.xml          # MJCF, relative to this file
base: {body: body, joint: root}
feet:
  # The sole rectangle is derived from the geoms (0.25 x 0.13 m here); `size: [l, w]` states it.
  left: {geoms: [l_foot], sole: l_sole_center}
  right: {geoms: [r_foot], sole: r_sole_center}
frames: {pelvis: pelvis, torso: torso, head: head_camera}
camera: head_camera          # the model's <camera> the depth camera renders from
joints:                      # [left, right]
  hip_yaw: [L_HIP_Y, R_HIP_Y]
  hip_roll: [L_HIP_R, R_HIP_R]
  hip_pitch: [L_HIP_P, R_HIP_P]
  knee: [L_KNEE_P, R_KNEE_P]
  ankle_pitch: [L_ANKLE_P, R_ANKLE_P]
  ankle_roll: [L_ANKLE_R, R_ANKLE_R]
  shoulder_roll: [L_SHOULDER_R, R_SHOULDER_R]
  waist: [CHEST_P, CHEST_Y]
  neck_yaw: NECK_Y
  neck_pitch: NECK_P
nominal_posture:             # knees bent, forearms forward, arms 0.08 rad in
  L_HIP_P: -0.4
  R_HIP_P: -0.4
  L_KNEE_P: 0.8
  R_KNEE_P: 0.8
  L_ANKLE_P: -0.4
  R_ANKLE_P: -0.4
  L_ELBOW_P: -0.5
  R_ELBOW_P: -0.5
  L_SHOULDER_R: -0.08
  R_SHOULDER_R: 0.08
limits:
  torque: ctrlrange          # the <motor>s' ctrlrange (x gear): HRP-4's torque limits
  speed: numeric             # <numeric name="wos_speed_limit_JOINT">: HRP-4's speed limits
body:                        # the planner's body model for this robot (docs/planner.md)
  radius: 0.32               # r_b: holds the arms while the waist sways over the support foot
  support_radius: 0.25       # r_s: the torso over the support sole
servo_gains:                 # [kp N m/rad, kd N m s/rad]; absent: derived (docs/robot.md)
  legs: [3000, 150]
  waist: [1500, 60]
  other: [1000, 30]
