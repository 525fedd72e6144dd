<mujoco><include file="robot.xml"/></mujoco>
