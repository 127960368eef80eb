<!--
  conav Jetbot, standalone: the robot of jetbot_robot.xml on a floor plane.
  Load this file from its own folder path (MuJoCo 2.2.2 resolves <include>
  relative to the top-level file's folder).
-->
<mujoco model="jetbot">
  <compiler angle="radian"/>
  <!-- 1 ms step (the brief's >= 1 kHz force loop); implicit integrator so the
       stiff wheel-speed servos (kv) stay stable. -->
  <option timestep="0.001" integrator="implicit"/>

  <visual>
    <global offwidth="1280" offheight="720"/>
    <map znear="0.005" zfar="100"/>
    <headlight ambient="0.25 0.25 0.25" diffuse="0.25 0.25 0.25" specular="0.05 0.05 0.05"/>
  </visual>

  <asset>
    <texture name="floor_grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.8 0.8 0.8" rgb2="0.7 0.7 0.7" mark="edge" markrgb="0.5 0.5 0.5"/>
    <material name="floor_mat" texture="floor_grid" texrepeat="4 4" texuniform="true"
              reflectance="0"/>
  </asset>

  <statistic center="0 0 0.05" extent="1"/>

  <worldbody>
    <light name="sun" directional="true" pos="0 0 5" dir="0 0 -1" diffuse="0.5 0.5 0.5"/>
    <geom name="floor" type="plane" size="2 2 0.05" material="floor_mat"/>
  </worldbody>

  <include file="jetbot_robot.xml"/>
</mujoco>
