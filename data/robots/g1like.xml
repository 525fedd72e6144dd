<!--
  g1like: a Unitree-G1-like humanoid for wos, written for MuJoCo 2.2.2 (docs/robot.md, "g1like").

  Figures (link offsets and orientations, masses, centres of mass, principal inertias and their
  axes, joint axes and ranges, motor torque limits and armatures) are those of the Unitree G1
  (29 degrees of freedom, revision 1.0) as published in google-deepmind/mujoco_menagerie,
  unitree_g1/g1_mjx.xml (its actuatorfrcrange and armature per joint class). Geometry is our own,
  after that file's collision primitives: capsules and spheres, and one box per foot (0.18 x
  0.072 m, the extent of the published foot box and its side capsules). The head, fixed to the
  torso in the G1 (no neck joint), carries the depth camera, pitched 0.6 rad down (our choice:
  with no neck pitch to look down, hrp4like's 0.35 rad left the treads before the feet unseen).
  No joint speed limits are given in that source: none are enforced (limits.speed: none).
  Robot geoms in group 1, contype 2 / conaffinity 1, as hrp4like's.

  Units: metres, kilograms, radians, newton-metres. Total mass 33.3 kg; standing height ~1.3 m.
-->
<mujoco model="g1like">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.002" gravity="0 0 -9.81" cone="elliptic" impratio="10"/>
  <size njmax="500" nconmax="200"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="2048"/>
    <map znear="0.01" zfar="50"/>
  </visual>
  <default>
    <default class="robot">
      <joint limited="true" damping="0.2" armature="0"/>
      <geom group="1" contype="2" conaffinity="1" condim="3" rgba="0.75 0.75 0.8 1" density="0"/>
      <default class="foot">
        <geom contype="2" conaffinity="1" condim="3" friction="1.0 0.005 0.0001" rgba="0.15 0.25 0.75 1"/>
      </default>
    </default>
    <motor ctrllimited="true"/>
  </default>
  <worldbody>
    <body name="body" pos="0 0 0.793" childclass="robot">
      <freejoint name="root"/>
      <inertial pos="0 0 -0.07605" quat="1 0 -0.000399148 0" mass="3.813" diaginertia="0.010549 0.0093089 0.0079184"/>
      <geom name="pelvis" type="sphere" size="0.07" pos="0 0 -0.08"/>
      <site name="pelvis" pos="0 0 0"/>
      <body name="left_hip_pitch_link" pos="0 0.064452 -0.1027">
        <inertial pos="0.002741 0.047791 -0.02606" quat="0.954862 0.293964 0.0302556 0.030122" mass="1.35" diaginertia="0.00181517 0.00153422 0.00116212"/>
        <joint name="L_HIP_P" axis="0 1 0" range="-2.5307 2.8798" armature="0.01017752004"/>
        <body name="left_hip_roll_link" pos="0 0.052 -0.030465" quat="0.996179 0 -0.0873386 0">
          <inertial pos="0.029812 -0.001045 -0.087934" quat="0.977808 -1.97119e-05 0.205576 -0.0403793" mass="1.52" diaginertia="0.00254986 0.00241169 0.00148755"/>
          <joint name="L_HIP_R" axis="1 0 0" range="-0.5236 2.9671" armature="0.025101925"/>
          <geom type="capsule" size="0.06" fromto="0.02 0 0 0.02 0 -0.08"/>
          <body name="left_hip_yaw_link" pos="0.025001 0 -0.12412">
            <inertial pos="-0.057709 -0.010981 -0.15078" quat="0.600598 0.15832 0.223482 0.751181" mass="1.702" diaginertia="0.00776166 0.00717575 0.00160139"/>
            <joint name="L_HIP_Y" axis="0 0 1" range="-2.7576 2.7576" armature="0.01017752004"/>
            <geom type="capsule" size="0.055" fromto="0 0 -0.03 -0.06 0 -0.17"/>
            <body name="left_knee_link" pos="-0.078273 0.0021489 -0.17734" quat="0.996179 0 0.0873386 0">
              <inertial pos="0.005457 0.003964 -0.12074" quat="0.923418 -0.0327699 0.0158246 0.382067" mass="1.932" diaginertia="0.0113804 0.0112778 0.00146458"/>
              <joint name="L_KNEE_P" axis="0 1 0" range="-0.087267 2.8798" armature="0.025101925"/>
              <geom type="capsule" size="0.045" fromto="0.01 0 0 0.01 0 -0.15"/>
              <geom type="capsule" size="0.03" fromto="0.01 0 -0.2 0.01 0 -0.28"/>
              <body name="left_ankle_pitch_link" pos="0 -9.4445e-05 -0.30001">
                <inertial pos="-0.007269 0 0.011137" quat="0.603053 0.369225 0.369225 0.603053" mass="0.074" diaginertia="1.89e-05 1.40805e-05 6.9195e-06"/>
                <joint name="L_ANKLE_P" axis="0 1 0" range="-0.87267 0.5236" armature="0.00721945"/>
                <body name="left_ankle_roll_link" pos="0 0 -0.017558">
                  <inertial pos="0.026505 0 -0.016425" quat="-0.000481092 0.728482 -0.000618967 0.685065" mass="0.608" diaginertia="0.00167218 0.0016161 0.000217621"/>
                  <joint name="L_ANKLE_R" axis="1 0 0" range="-0.2618 0.2618" armature="0.00721945"/>
                  <geom name="l_foot" class="foot" type="box" size="0.09 0.036 0.01" pos="0.04 0 -0.027"/>
                  <site name="l_sole_center" pos="0.04 0 -0.037"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_hip_pitch_link" pos="0 -0.064452 -0.1027">
        <inertial pos="0.002741 -0.047791 -0.02606" quat="0.954862 -0.293964 0.0302556 -0.030122" mass="1.35" diaginertia="0.00181517 0.00153422 0.00116212"/>
        <joint name="R_HIP_P" axis="0 1 0" range="-2.5307 2.8798" armature="0.01017752004"/>
        <body name="right_hip_roll_link" pos="0 -0.052 -0.030465" quat="0.996179 0 -0.0873386 0">
          <inertial pos="0.029812 0.001045 -0.087934" quat="0.977808 1.97119e-05 0.205576 0.0403793" mass="1.52" diaginertia="0.00254986 0.00241169 0.00148755"/>
          <joint name="R_HIP_R" axis="1 0 0" range="-2.9671 0.5236" armature="0.025101925"/>
          <geom type="capsule" size="0.06" fromto="0.02 0 0 0.02 0 -0.08"/>
          <body name="right_hip_yaw_link" pos="0.025001 0 -0.12412">
            <inertial pos="-0.057709 -0.010981 -0.15078" quat="0.751181 0.223482 0.15832 0.600598" mass="1.702" diaginertia="0.00776166 0.00717575 0.00160139"/>
            <joint name="R_HIP_Y" axis="0 0 1" range="-2.7576 2.7576" armature="0.01017752004"/>
            <geom type="capsule" size="0.055" fromto="0 0 -0.03 -0.06 0 -0.17"/>
            <body name="right_knee_link" pos="-0.078273 -0.0021489 -0.17734" quat="0.996179 0 0.0873386 0">
              <inertial pos="0.005457 -0.003964 -0.12074" quat="0.923418 0.0327699 0.0158246 -0.382067" mass="1.932" diaginertia="0.0113804 0.0112778 0.00146458"/>
              <joint name="R_KNEE_P" axis="0 1 0" range="-0.087267 2.8798" armature="0.025101925"/>
              <geom type="capsule" size="0.045" fromto="0.01 0 0 0.01 0 -0.15"/>
              <geom type="capsule" size="0.03" fromto="0.01 0 -0.2 0.01 0 -0.28"/>
              <body name="right_ankle_pitch_link" pos="0 9.4445e-05 -0.30001">
                <inertial pos="-0.007269 0 0.011137" quat="0.603053 0.369225 0.369225 0.603053" mass="0.074" diaginertia="1.89e-05 1.40805e-05 6.9195e-06"/>
                <joint name="R_ANKLE_P" axis="0 1 0" range="-0.87267 0.5236" armature="0.00721945"/>
                <body name="right_ankle_roll_link" pos="0 0 -0.017558">
                  <inertial pos="0.026505 0 -0.016425" quat="0.000481092 0.728482 0.000618967 0.685065" mass="0.608" diaginertia="0.00167218 0.0016161 0.000217621"/>
                  <joint name="R_ANKLE_R" axis="1 0 0" range="-0.2618 0.2618" armature="0.00721945"/>
                  <geom name="r_foot" class="foot" type="box" size="0.09 0.036 0.01" pos="0.04 0 -0.027"/>
                  <site name="r_sole_center" pos="0.04 0 -0.037"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="waist_yaw_link">
        <inertial pos="0.003494 0.000233 0.018034" quat="0.289697 0.591001 -0.337795 0.672821" mass="0.214" diaginertia="0.000163531 0.000107714 0.000102205"/>
        <joint name="WAIST_Y" axis="0 0 1" range="-2.618 2.618" armature="0.01017752004"/>
        <body name="waist_roll_link" pos="-0.0039635 0 0.044">
          <inertial pos="0 2.3e-05 0" quat="0.5 0.5 -0.5 0.5" mass="0.086" diaginertia="8.245e-06 7.079e-06 6.339e-06"/>
          <joint name="WAIST_R" axis="1 0 0" range="-0.52 0.52" armature="0.00721945"/>
          <body name="torso_link">
            <inertial pos="0.00203158 0.000339683 0.184568" quat="0.999803 -6.03319e-05 0.0198256 0.00131986" mass="7.818" diaginertia="0.121847 0.109825 0.0273735"/>
            <joint name="WAIST_P" axis="0 1 0" range="-0.52 0.52" armature="0.00721945"/>
            <geom name="torso" type="capsule" size="0.09" fromto="0.01 0 0.08 0.01 0 0.2"/>
            <geom name="head" type="sphere" size="0.06" pos="0 0 0.43"/>
            <site name="torso" pos="0 0 0.15"/>
            <camera name="head_camera" pos="0.06 0 0.45" xyaxes="0 -1 0 0.56464 0 0.82534" fovy="58"/>
            <site name="head_camera" pos="0.06 0 0.45"/>
            <body name="left_shoulder_pitch_link" pos="0.0039563 0.10022 0.24778" quat="0.990264 0.139201 1.38722e-05 -9.86868e-05">
              <inertial pos="0 0.035892 -0.011628" quat="0.654152 0.0130458 -0.326267 0.68225" mass="0.718" diaginertia="0.000465864 0.000432842 0.000406394"/>
              <joint name="L_SHOULDER_P" axis="0 1 0" range="-3.0892 2.6704" armature="0.003609725"/>
              <body name="left_shoulder_roll_link" pos="0 0.038 -0.013831" quat="0.990268 -0.139172 0 0">
                <inertial pos="-0.000227 0.00727 -0.063243" quat="0.701256 -0.0196223 -0.00710317 0.712604" mass="0.643" diaginertia="0.000691311 0.000618011 0.000388977"/>
                <joint name="L_SHOULDER_R" axis="1 0 0" range="-1.5882 2.2515" armature="0.003609725"/>
                <body name="left_shoulder_yaw_link" pos="0 0.00624 -0.1032">
                  <inertial pos="0.010773 -0.002949 -0.072009" quat="0.716879 -0.0964829 -0.0679942 0.687134" mass="0.734" diaginertia="0.00106187 0.00103217 0.000400661"/>
                  <joint name="L_SHOULDER_Y" axis="0 0 1" range="-2.618 2.618" armature="0.003609725"/>
                  <geom type="capsule" size="0.035" fromto="0 0 -0.08 0 0 0.05"/>
                  <body name="left_elbow_link" pos="0.015783 0 -0.080518">
                    <inertial pos="0.064956 0.004454 -0.010062" quat="0.541765 0.636132 0.388821 0.388129" mass="0.6" diaginertia="0.000443035 0.000421612 0.000259353"/>
                    <joint name="L_ELBOW_P" axis="0 1 0" range="-1.0472 2.0944" armature="0.003609725"/>
                    <geom type="capsule" size="0.035" fromto="-0.01 0 -0.01 0.08 0 -0.01"/>
                    <body name="left_wrist_roll_link" pos="0.1 0.00188791 -0.01">
                      <inertial pos="0.0171394 0.000537591 4.8864e-07" quat="0.575338 0.411667 -0.574906 0.411094" mass="0.085445" diaginertia="5.48211e-05 4.96646e-05 3.57798e-05"/>
                      <joint name="L_WRIST_R" axis="1 0 0" range="-1.97222 1.97222" armature="0.003609725"/>
                      <body name="left_wrist_pitch_link" pos="0.038 0 0">
                        <inertial pos="0.0229999 -0.00111685 -0.00111658" quat="0.249998 0.661363 0.293036 0.643608" mass="0.48405" diaginertia="0.000430353 0.000429873 0.000164648"/>
                        <joint name="L_WRIST_P" axis="0 1 0" range="-1.61443 1.61443" armature="0.00425"/>
                        <geom type="capsule" size="0.035" fromto="-0.01 0 0 0.06 0 0"/>
                        <body name="left_wrist_yaw_link" pos="0.046 0 0">
                          <inertial pos="0.0708244 0.000191745 0.00161742" quat="0.510571 0.526295 0.468078 0.493188" mass="0.254576" diaginertia="0.000646113 0.000559993 0.000147566"/>
                          <joint name="L_WRIST_Y" axis="0 0 1" range="-1.61443 1.61443" armature="0.00425"/>
                          <geom type="capsule" size="0.035" fromto="0.07 0 0 0.15 -0.02 0"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
            <body name="right_shoulder_pitch_link" pos="0.0039563 -0.10022 0.24778" quat="0.990264 -0.139201 1.38722e-05 9.86868e-05">
              <inertial pos="0 0.035892 -0.011628" quat="0.68225 -0.326267 0.0130458 0.654152" mass="0.718" diaginertia="0.000465864 0.000432842 0.000406394"/>
              <joint name="R_SHOULDER_P" axis="0 1 0" range="-3.0892 2.6704" armature="0.003609725"/>
              <body name="right_shoulder_roll_link" pos="0 -0.038 -0.013831" quat="0.990268 0.139172 0 0">
                <inertial pos="-0.000227 0.00727 -0.063243" quat="0.712604 -0.00710317 -0.0196223 0.701256" mass="0.643" diaginertia="0.000691311 0.000618011 0.000388977"/>
                <joint name="R_SHOULDER_R" axis="1 0 0" range="-2.2515 1.5882" armature="0.003609725"/>
                <body name="right_shoulder_yaw_link" pos="0 -0.00624 -0.1032">
                  <inertial pos="0.010773 -0.002949 -0.072009" quat="0.687134 -0.0679942 -0.0964829 0.716879" mass="0.734" diaginertia="0.00106187 0.00103217 0.000400661"/>
                  <joint name="R_SHOULDER_Y" axis="0 0 1" range="-2.618 2.618" armature="0.003609725"/>
                  <geom type="capsule" size="0.035" fromto="0 0 -0.08 0 0 0.05"/>
                  <body name="right_elbow_link" pos="0.015783 0 -0.080518">
                    <inertial pos="0.064956 0.004454 -0.010062" quat="0.388129 0.388821 0.636132 0.541765" mass="0.6" diaginertia="0.000443035 0.000421612 0.000259353"/>
                    <joint name="R_ELBOW_P" axis="0 1 0" range="-1.0472 2.0944" armature="0.003609725"/>
                    <geom type="capsule" size="0.035" fromto="-0.01 0 -0.01 0.08 0 -0.01"/>
                    <body name="right_wrist_roll_link" pos="0.1 -0.00188791 -0.01">
                      <inertial pos="0.0171394 0.000537591 4.8864e-07" quat="0.411667 0.575338 -0.411094 0.574906" mass="0.085445" diaginertia="5.48211e-05 4.96646e-05 3.57798e-05"/>
                      <joint name="R_WRIST_R" axis="1 0 0" range="-1.97222 1.97222" armature="0.003609725"/>
                      <body name="right_wrist_pitch_link" pos="0.038 0 0">
                        <inertial pos="0.0229999 -0.00111685 -0.00111658" quat="0.643608 0.293036 0.661363 0.249998" mass="0.48405" diaginertia="0.000430353 0.000429873 0.000164648"/>
                        <joint name="R_WRIST_P" axis="0 1 0" range="-1.61443 1.61443" armature="0.00425"/>
                        <geom type="capsule" size="0.035" fromto="-0.01 0 0 0.06 0 0"/>
                        <body name="right_wrist_yaw_link" pos="0.046 0 0">
                          <inertial pos="0.0708244 0.000191745 0.00161742" quat="0.493188 0.468078 0.526295 0.510571" mass="0.254576" diaginertia="0.000646113 0.000559993 0.000147566"/>
                          <joint name="R_WRIST_Y" axis="0 0 1" range="-1.61443 1.61443" armature="0.00425"/>
                          <geom type="capsule" size="0.035" fromto="0.07 0 0 0.15 0.02 0"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="L_HIP_P" joint="L_HIP_P" ctrlrange="-88 88"/>
    <motor name="L_HIP_R" joint="L_HIP_R" ctrlrange="-139 139"/>
    <motor name="L_HIP_Y" joint="L_HIP_Y" ctrlrange="-88 88"/>
    <motor name="L_KNEE_P" joint="L_KNEE_P" ctrlrange="-139 139"/>
    <motor name="L_ANKLE_P" joint="L_ANKLE_P" ctrlrange="-50 50"/>
    <motor name="L_ANKLE_R" joint="L_ANKLE_R" ctrlrange="-50 50"/>
    <motor name="R_HIP_P" joint="R_HIP_P" ctrlrange="-88 88"/>
    <motor name="R_HIP_R" joint="R_HIP_R" ctrlrange="-139 139"/>
    <motor name="R_HIP_Y" joint="R_HIP_Y" ctrlrange="-88 88"/>
    <motor name="R_KNEE_P" joint="R_KNEE_P" ctrlrange="-139 139"/>
    <motor name="R_ANKLE_P" joint="R_ANKLE_P" ctrlrange="-50 50"/>
    <motor name="R_ANKLE_R" joint="R_ANKLE_R" ctrlrange="-50 50"/>
    <motor name="WAIST_Y" joint="WAIST_Y" ctrlrange="-88 88"/>
    <motor name="WAIST_R" joint="WAIST_R" ctrlrange="-50 50"/>
    <motor name="WAIST_P" joint="WAIST_P" ctrlrange="-50 50"/>
    <motor name="L_SHOULDER_P" joint="L_SHOULDER_P" ctrlrange="-25 25"/>
    <motor name="L_SHOULDER_R" joint="L_SHOULDER_R" ctrlrange="-25 25"/>
    <motor name="L_SHOULDER_Y" joint="L_SHOULDER_Y" ctrlrange="-25 25"/>
    <motor name="L_ELBOW_P" joint="L_ELBOW_P" ctrlrange="-25 25"/>
    <motor name="L_WRIST_R" joint="L_WRIST_R" ctrlrange="-25 25"/>
    <motor name="L_WRIST_P" joint="L_WRIST_P" ctrlrange="-5 5"/>
    <motor name="L_WRIST_Y" joint="L_WRIST_Y" ctrlrange="-5 5"/>
    <motor name="R_SHOULDER_P" joint="R_SHOULDER_P" ctrlrange="-25 25"/>
    <motor name="R_SHOULDER_R" joint="R_SHOULDER_R" ctrlrange="-25 25"/>
    <motor name="R_SHOULDER_Y" joint="R_SHOULDER_Y" ctrlrange="-25 25"/>
    <motor name="R_ELBOW_P" joint="R_ELBOW_P" ctrlrange="-25 25"/>
    <motor name="R_WRIST_R" joint="R_WRIST_R" ctrlrange="-25 25"/>
    <motor name="R_WRIST_P" joint="R_WRIST_P" ctrlrange="-5 5"/>
    <motor name="R_WRIST_Y" joint="R_WRIST_Y" ctrlrange="-5 5"/>
  </actuator>
</mujoco>
