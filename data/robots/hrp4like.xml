<!--
  hrp4like: an HRP-4-like humanoid for wos, written for MuJoCo 2.2.2.

  Kinematic and inertial parameters (link offsets, masses, centres of mass, inertias, joint axes,
  ranges and torque limits) are HRP-4's, as tabulated in docs/robot.md. Bodies without a joint of
  their own (ankle plates, wrists, hands and fingers) are lumped into their parent body, with mass,
  centre of mass and inertia combined exactly (parallel-axis theorem). The sole frames' 1 kg
  placeholder masses of the source table are not physical and are left out. Geometry is our own:
  simple boxes, capsules and a sphere, of which only the two foot boxes touch the ground while
  walking; the others collide with the world (so a fall is a contact) but never with each other.
  Every robot geom is in geom group 1 (the world's are in group 0), so that the simulated head
  depth camera (wos::sim::DepthSensor) does not see the robot itself.

  Joint armature (reflected rotor inertia, rotor inertia x gear ratio^2) [kg m^2]: no HRP-4 figure
  is published, so each joint takes the equivalent rotor inertia of the same-named joint of AIST's
  HRP-4C (choreonoid/choreonoid share/model/HRP4C/HRP4C.body, rebuilt from isri-aist/
  hrp4c_description vrml/HRP4Cmain.wrl), on the assumption that HRP-4 reuses HRP-4C's actuators
  (Kaneko et al., IROS 2011: HRP-4 applies HRP-4C's high-density implementation). Likely error: a
  factor 2-3 either way (JVRC-1's values, jvrc/model JVRC-1/main.wrl, lie within 0.4-7.6x of
  these); the controller is checked at half and twice these values (docs/robot.md).
  Joint speed limits: the <custom> numerics below (HRP-4's, docs/robot.md).

  Units: metres, kilograms, radians, newton-metres. Total mass 38.05 kg; standing height ~1.5 m.
-->
<mujoco model="hrp4like">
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
      <geom group="1" contype="2" conaffinity="1" condim="3" rgba="0.85 0.85 0.9 1" density="0"/>
      <default class="foot">
        <geom contype="2" conaffinity="1" condim="3" friction="1.0 0.005 0.0001" rgba="0.15 0.25 0.75 1"
              solref="0.005 1" solimp="0.95 0.99 0.001"/>
      </default>
    </default>
    <motor ctrllimited="true"/>
  </default>
  <worldbody>
    <body name="body" pos="0 0 0.80" childclass="robot">
      <freejoint name="root"/>
      <inertial pos="-0.0215609 0.00145914 0.141115" mass="6.93472" fullinertia="0.0577608 0.0285208 0.0552773 7.32888e-05 0.0014889 -0.000757175"/>
      <geom name="pelvis" type="box" size="0.09 0.13 0.07" pos="-0.01 0 0.07"/>
      <site name="pelvis" pos="0 0 0"/>
      <body name="R_HIP_Y_LINK" pos="0 -0.0875 0">
        <joint name="R_HIP_Y" armature="0.023625" axis="0 0 1" range="-0.785398 0.785398"/>
        <inertial pos="-0.0166766 2e-08 0.0499313" mass="1.1356" fullinertia="0.00151524 0.00231285 0.00149651 -2.79173e-07 -0.000485665 1.11516e-09"/>
        <body name="R_HIP_R_LINK" pos="0 0 0">
          <joint name="R_HIP_R" armature="0.08832" axis="1 0 0" range="-0.436332 0.436332"/>
          <inertial pos="-0.00431692 0.00595121 -0.00052352" mass="0.584941" fullinertia="0.00046475 0.00029804 0.00061763 -1.50801e-05 -6.49899e-07 2.39022e-06"/>
          <body name="R_HIP_P_LINK" pos="0 0 0">
            <joint name="R_HIP_P" armature="0.089427" axis="0 1 0" range="-1.3439 0.418879"/>
            <inertial pos="0.00401404 0.0153028 -0.188517" mass="2.0648" fullinertia="0.0316043 0.0307024 0.00275655 -3.38176e-06 0.000639667 0.00133966"/>
            <geom type="capsule" fromto="0 0 0 0 0.01905 -0.358" size="0.04"/>
            <geom type="capsule" fromto="0 0 -0.02 0 0.01905 -0.33" size="0.055"/>
            <body name="R_KNEE_P_LINK" pos="0 0.01905 -0.358">
              <joint name="R_KNEE_P" armature="0.15948" axis="0 1 0" range="0.0122173 2.17643"/>
              <inertial pos="-0.0112211 -0.00133701 -0.152529" mass="2.08123" fullinertia="0.0190044 0.0194409 0.00189659 -4.74993e-06 -0.0014589 2.00784e-05"/>
              <geom type="capsule" fromto="0 0 0 0 0 -0.341151" size="0.04"/>
              <geom type="capsule" fromto="0 0 -0.03 0 0 -0.30" size="0.045"/>
              <body name="R_ANKLE_P_LINK" pos="0 0 -0.341151">
                <joint name="R_ANKLE_P" armature="0.12255" axis="0 1 0" range="-0.989602 0.267035"/>
                <inertial pos="-0.00368911 -0.00015844 0.00129883" mass="0.267847" fullinertia="8.094e-05 0.00015522 0.00017313 -1.59999e-07 -1.33006e-06 -6.99987e-08"/>
                <body name="R_ANKLE_R_LINK" pos="0 0 0">
                  <joint name="R_ANKLE_R" armature="0.019043" axis="1 0 0" range="-0.593412 0.593412"/>
                  <inertial pos="0.00313026 -0.00506513 -0.0604798" mass="1.30119" fullinertia="0.00252412 0.00398445 0.00463106 6.23729e-05 0.000302371 -0.00012208"/>
                  <!-- lumped: r_ankle r_sole -->
                  <geom name="r_foot" class="foot" type="box" size="0.125 0.065 0.025" pos="0 -0.01 -0.068"/>
                  <site name="r_sole" pos="0 0 -0.093"/>
                  <site name="r_sole_center" pos="0 -0.01 -0.093"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="L_HIP_Y_LINK" pos="0 0.0875 0">
        <joint name="L_HIP_Y" armature="0.023625" axis="0 0 1" range="-0.785398 0.785398"/>
        <inertial pos="-0.0166766 2e-08 0.0499313" mass="1.1356" fullinertia="0.00151524 0.00231285 0.00149651 -2.79173e-07 -0.000485665 1.11516e-09"/>
        <body name="L_HIP_R_LINK" pos="0 0 0">
          <joint name="L_HIP_R" armature="0.08832" axis="1 0 0" range="-0.436332 0.436332"/>
          <inertial pos="-0.00431692 0.00595121 -0.00052352" mass="0.584941" fullinertia="0.00046475 0.00029804 0.00061763 -1.50801e-05 -6.49899e-07 2.39022e-06"/>
          <body name="L_HIP_P_LINK" pos="0 0 0">
            <joint name="L_HIP_P" armature="0.089427" axis="0 1 0" range="-1.3439 0.418879"/>
            <inertial pos="0.00400906 -0.00541624 -0.188276" mass="2.06366" fullinertia="0.0317438 0.0306862 0.00291548 9.78407e-05 0.000639093 -0.00254187"/>
            <geom type="capsule" fromto="0 0 0 0 -0.01905 -0.358" size="0.04"/>
            <geom type="capsule" fromto="0 0 -0.02 0 -0.01905 -0.33" size="0.055"/>
            <body name="L_KNEE_P_LINK" pos="0 -0.01905 -0.358">
              <joint name="L_KNEE_P" armature="0.15948" axis="0 1 0" range="0.0122173 2.17643"/>
              <inertial pos="-0.0112211 -0.00133701 -0.152529" mass="2.08123" fullinertia="0.0190044 0.0194409 0.00189659 -4.74993e-06 -0.0014589 2.00784e-05"/>
              <geom type="capsule" fromto="0 0 0 0 0 -0.341151" size="0.04"/>
              <geom type="capsule" fromto="0 0 -0.03 0 0 -0.30" size="0.045"/>
              <body name="L_ANKLE_P_LINK" pos="0 0 -0.341151">
                <joint name="L_ANKLE_P" armature="0.12255" axis="0 1 0" range="-0.989602 0.267035"/>
                <inertial pos="-0.00368911 -0.00015844 0.00129883" mass="0.267847" fullinertia="8.094e-05 0.00015522 0.00017313 -1.59999e-07 -1.33006e-06 -6.99987e-08"/>
                <body name="L_ANKLE_R_LINK" pos="0 0 0">
                  <joint name="L_ANKLE_R" armature="0.019043" axis="1 0 0" range="-0.593412 0.593412"/>
                  <inertial pos="0.00313026 0.00506513 -0.0604798" mass="1.30119" fullinertia="0.00252412 0.00398445 0.00463106 -6.23729e-05 0.000302371 0.00012208"/>
                  <!-- lumped: l_ankle l_sole -->
                  <geom name="l_foot" class="foot" type="box" size="0.125 0.065 0.025" pos="0 0.01 -0.068"/>
                  <site name="l_sole" pos="0 0 -0.093"/>
                  <site name="l_sole_center" pos="0 0.01 -0.093"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="CHEST_P_LINK" pos="0.01 0 0.197">
        <joint name="CHEST_P" armature="0.44714" axis="0 1 0" range="-0.20944 0.523599"/>
        <inertial pos="-0.00442006 0.00280574 0.0366487" mass="1.24072" fullinertia="0.00250228 0.00266086 0.0015461 -1.57202e-05 -1.986e-05 0.000131791"/>
        <body name="torso" pos="0 0 0">
          <joint name="CHEST_Y" armature="0.38813" axis="0 0 1" range="-0.610865 0.610865"/>
          <inertial pos="-0.0286885 -0.00245957 0.204007" mass="6.67348" fullinertia="0.0665628 0.0550898 0.0426274 -9.68134e-05 0.00599105 -0.000175556"/>
          <geom type="capsule" fromto="0 0 0 -0.04 0 0.434" size="0.04"/>
          <geom type="capsule" fromto="0 0 0 -0.04 -0.17 0.285" size="0.04"/>
          <geom type="capsule" fromto="0 0 0 -0.04 0.17 0.285" size="0.04"/>
          <geom name="torso" type="box" size="0.11 0.15 0.14" pos="-0.03 0 0.22"/>
          <site name="torso" pos="0 0 0.2"/>
          <body name="NECK_Y_LINK" pos="-0.04 0 0.434">
            <joint name="NECK_Y" armature="0.12719" axis="0 0 1" range="-1.22173 1.22173"/>
            <inertial pos="-0.0114244 0.00157484 -0.0213489" mass="0.412148" fullinertia="0.00061014 0.00068918 0.00040587 4.35004e-06 7.32902e-05 -1.38402e-05"/>
            <body name="NECK_P_LINK" pos="0 0 0">
              <joint name="NECK_P" armature="0.12719" axis="0 1 0" range="-0.523599 0.436332"/>
              <inertial pos="0.00532833 -0.00053047 0.0176936" mass="0.222975" fullinertia="0.00069884 0.00093286 0.00100342 -6.99995e-07 3.33e-05 -1.50993e-06"/>
              <geom name="head" type="sphere" size="0.09" pos="0.01 0 0.0"/>
              <!-- Pitched 0.35 rad down in the head (as RGB-D cameras on walking humanoids are), with a
                   RealSense D435-like 58 deg vertical field of view: with the neck at its limit the
                   ground is seen from ~0.4 m ahead of the feet. -->
              <camera name="head_camera" pos="0.09 0 0.02" xyaxes="0 -1 0 0.34290 0 0.93937" fovy="58"/>
              <site name="head_camera" pos="0.09 0 0.02"/>
            </body>
          </body>
          <body name="R_SHOULDER_P_LINK" pos="-0.04 -0.17 0.285">
            <joint name="R_SHOULDER_P" armature="0.15525" axis="0 1 0" range="-2.56563 1.0472"/>
            <inertial pos="0.00141599 0.0425757 0.00031503" mass="0.420491" fullinertia="0.00044203 0.00014181 0.00044502 -4.93025e-06 -6.09961e-07 -3.3402e-06"/>
            <body name="R_SHOULDER_R_LINK" pos="0 0 0">
              <joint name="R_SHOULDER_R" armature="0.15625" axis="1 0 0" range="-1.55334 0.174533"/>
              <inertial pos="0.00019752 -0.00272557 -0.0419114" mass="0.520709" fullinertia="0.00062647 0.00071812 0.00029856 -7.29987e-06 -6.47601e-05 1.818e-05"/>
              <body name="R_SHOULDER_Y_LINK" pos="0 0 0">
                <joint name="R_SHOULDER_Y" armature="0.01628" axis="0 0 1" range="-1.6057 1.6057"/>
                <inertial pos="-0.00273859 -0.00036268 -0.174266" mass="1.0874" fullinertia="0.00553694 0.00556222 0.00071841 1.18015e-05 -4.295e-05 -9.379e-05"/>
                <geom type="capsule" fromto="0 0 0 0 0 -0.283" size="0.04"/>
                <body name="R_ELBOW_P_LINK" pos="0 0 -0.283">
                  <joint name="R_ELBOW_P" armature="0.225" axis="0 1 0" range="-2.14675 0.0349066"/>
                  <inertial pos="-0.00572677 -0.00101738 -0.186444" mass="1.82178" fullinertia="0.0212876 0.0217534 0.0012383 -2.59415e-05 0.000967509 -0.000372921"/>
                  <!-- lumped: R_WRIST_Y_LINK R_WRIST_P_LINK r_wrist R_HAND_J0_LINK R_HAND_J1_LINK R_F22_LINK R_F23_LINK R_F32_LINK R_F33_LINK R_F42_LINK R_F43_LINK R_F52_LINK R_F53_LINK -->
                  <geom type="capsule" fromto="0 0 0 0 0 -0.30" size="0.035"/>
                </body>
              </body>
            </body>
          </body>
          <body name="L_SHOULDER_P_LINK" pos="-0.04 0.17 0.285">
            <joint name="L_SHOULDER_P" armature="0.15525" axis="0 1 0" range="-2.56563 1.0472"/>
            <inertial pos="0.00141599 -0.0425757 -0.00031503" mass="0.420491" fullinertia="0.00044203 0.00014181 0.00044502 4.93025e-06 6.09961e-07 -3.3402e-06"/>
            <body name="L_SHOULDER_R_LINK" pos="0 0 0">
              <joint name="L_SHOULDER_R" armature="0.15625" axis="1 0 0" range="-0.174533 1.55334"/>
              <inertial pos="0.00019752 -8.916e-05 -0.0419114" mass="0.520709" fullinertia="0.00063033 0.00071812 0.00030242 -6.01001e-06 -6.476e-05 -2.89502e-05"/>
              <body name="L_SHOULDER_Y_LINK" pos="0 0 0">
                <joint name="L_SHOULDER_Y" armature="0.01628" axis="0 0 1" range="-1.6057 1.6057"/>
                <inertial pos="-0.00273859 -0.00036268 -0.174266" mass="1.0874" fullinertia="0.00553694 0.00556222 0.00071841 1.18015e-05 -4.295e-05 -9.379e-05"/>
                <geom type="capsule" fromto="0 0 0 0 0 -0.283" size="0.04"/>
                <body name="L_ELBOW_P_LINK" pos="0 0 -0.283">
                  <joint name="L_ELBOW_P" armature="0.225" axis="0 1 0" range="-2.14675 0.0349066"/>
                  <inertial pos="-0.00617573 0.00138036 -0.186444" mass="1.82178" fullinertia="0.021286 0.0217436 0.00122683 3.64803e-05 0.000954694 0.000272068"/>
                  <!-- lumped: L_WRIST_Y_LINK L_WRIST_P_LINK l_wrist L_HAND_J0_LINK L_HAND_J1_LINK L_F22_LINK L_F23_LINK L_F32_LINK L_F33_LINK L_F42_LINK L_F43_LINK L_F52_LINK L_F53_LINK -->
                  <geom type="capsule" fromto="0 0 0 0 0 -0.30" size="0.035"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <!-- Joint speed limits [rad/s]: HRP-4's, from the <limit velocity> of the HRP-4 URDF published
       by DIAG Robotics Lab (repository ismpc, urdf/hrp4.urdf); read by wos::sim::Simulation. -->
  <custom>
    <numeric name="wos_speed_limit_R_HIP_Y" data="5.08"/>
    <numeric name="wos_speed_limit_R_HIP_R" data="2.83"/>
    <numeric name="wos_speed_limit_R_HIP_P" data="5.52"/>
    <numeric name="wos_speed_limit_R_KNEE_P" data="2.62"/>
    <numeric name="wos_speed_limit_R_ANKLE_P" data="4.71"/>
    <numeric name="wos_speed_limit_R_ANKLE_R" data="5.03"/>
    <numeric name="wos_speed_limit_L_HIP_Y" data="5.08"/>
    <numeric name="wos_speed_limit_L_HIP_R" data="2.83"/>
    <numeric name="wos_speed_limit_L_HIP_P" data="5.52"/>
    <numeric name="wos_speed_limit_L_KNEE_P" data="2.62"/>
    <numeric name="wos_speed_limit_L_ANKLE_P" data="4.71"/>
    <numeric name="wos_speed_limit_L_ANKLE_R" data="5.03"/>
    <numeric name="wos_speed_limit_CHEST_P" data="5.52"/>
    <numeric name="wos_speed_limit_CHEST_Y" data="5.93"/>
    <numeric name="wos_speed_limit_NECK_Y" data="4.12"/>
    <numeric name="wos_speed_limit_NECK_P" data="4.12"/>
    <numeric name="wos_speed_limit_R_SHOULDER_P" data="2.96"/>
    <numeric name="wos_speed_limit_R_SHOULDER_R" data="2.05"/>
    <numeric name="wos_speed_limit_R_SHOULDER_Y" data="2.94"/>
    <numeric name="wos_speed_limit_R_ELBOW_P" data="2.65"/>
    <numeric name="wos_speed_limit_L_SHOULDER_P" data="2.96"/>
    <numeric name="wos_speed_limit_L_SHOULDER_R" data="2.05"/>
    <numeric name="wos_speed_limit_L_SHOULDER_Y" data="2.94"/>
    <numeric name="wos_speed_limit_L_ELBOW_P" data="2.65"/>
  </custom>
  <actuator>
    <motor name="R_HIP_Y" joint="R_HIP_Y" ctrlrange="-41.65 41.65"/>
    <motor name="R_HIP_R" joint="R_HIP_R" ctrlrange="-224.91 224.91"/>
    <motor name="R_HIP_P" joint="R_HIP_P" ctrlrange="-114.95 114.95"/>
    <motor name="R_KNEE_P" joint="R_KNEE_P" ctrlrange="-242.76 242.76"/>
    <motor name="R_ANKLE_P" joint="R_ANKLE_P" ctrlrange="-163.41 163.41"/>
    <motor name="R_ANKLE_R" joint="R_ANKLE_R" ctrlrange="-42.07 42.07"/>
    <motor name="L_HIP_Y" joint="L_HIP_Y" ctrlrange="-41.65 41.65"/>
    <motor name="L_HIP_R" joint="L_HIP_R" ctrlrange="-224.91 224.91"/>
    <motor name="L_HIP_P" joint="L_HIP_P" ctrlrange="-114.95 114.95"/>
    <motor name="L_KNEE_P" joint="L_KNEE_P" ctrlrange="-242.76 242.76"/>
    <motor name="L_ANKLE_P" joint="L_ANKLE_P" ctrlrange="-163.41 163.41"/>
    <motor name="L_ANKLE_R" joint="L_ANKLE_R" ctrlrange="-42.07 42.07"/>
    <motor name="CHEST_P" joint="CHEST_P" ctrlrange="-114.95 114.95"/>
    <motor name="CHEST_Y" joint="CHEST_Y" ctrlrange="-107.1 107.1"/>
    <motor name="NECK_Y" joint="NECK_Y" ctrlrange="-12.4 12.4"/>
    <motor name="NECK_P" joint="NECK_P" ctrlrange="-12.4 12.4"/>
    <motor name="R_SHOULDER_P" joint="R_SHOULDER_P" ctrlrange="-214.2 214.2"/>
    <motor name="R_SHOULDER_R" joint="R_SHOULDER_R" ctrlrange="-60.6 60.6"/>
    <motor name="R_SHOULDER_Y" joint="R_SHOULDER_Y" ctrlrange="-63.82 63.82"/>
    <motor name="R_ELBOW_P" joint="R_ELBOW_P" ctrlrange="-46.99 46.99"/>
    <motor name="L_SHOULDER_P" joint="L_SHOULDER_P" ctrlrange="-214.2 214.2"/>
    <motor name="L_SHOULDER_R" joint="L_SHOULDER_R" ctrlrange="-60.6 60.6"/>
    <motor name="L_SHOULDER_Y" joint="L_SHOULDER_Y" ctrlrange="-63.82 63.82"/>
    <motor name="L_ELBOW_P" joint="L_ELBOW_P" ctrlrange="-46.99 46.99"/>
  </actuator>
  <sensor>
    <framepos name="head_camera_pos" objtype="site" objname="head_camera"/>
    <framequat name="head_camera_quat" objtype="site" objname="head_camera"/>
  </sensor>
</mujoco>
