<mujoco>
  <compiler meshdir="meshes" autolimits="true"/>
  <asset><mesh name="m" file="m.obj"/></asset>
  <worldbody>
    <body name="b"><joint name="j" range="-1 1" actuatorfrcrange="-2 2"/><geom type="mesh" mesh="m"/></body>
  </worldbody>
  <include file="part.xml"/>
</mujoco>
