<!--
  conav example scene for MuJoCo 2.2.2: arena floor, cylinder obstacles,
  the Jetbot (jetbot_robot.xml) and the virtual stylus (stylus.xml).

  <include> in 2.2.2 is textual: the included file's <mujoco> children are
  pasted here. Paths resolve relative to the folder of the TOP-LEVEL file
  (load this file by its path; nested includes too), each file can be
  included once, and repeated top-level sections (<default>, <asset>,
  <worldbody>, <option>, ...) merge. Loading from memory: put scene.xml,
  jetbot_robot.xml and stylus.xml in one mjVFS under these names.
  jetbot.xml is not included here (it brings its own floor and option).

  Names code may rely on: obstacles `obstacle_<i>` (cylinder geoms of the
  world body, contype=conaffinity=1); robot geoms `jetbot_*` (contype 2);
  stylus geoms `stylus_*` (no contacts); camera `top`.
-->
<mujoco model="conav_scene">
  <compiler angle="radian"/>
  <!-- 1 ms step: the force loop runs every physics step (>= 1 kHz, design
       brief). Implicit integrator: stiff wheel servos and the stylus's
       spring/damper stay stable. -->
  <option timestep="0.001" integrator="implicit"/>

  <!-- Free camera frames the arena (the stylus, 7 m off, is excluded). -->
  <statistic center="0 0 0" extent="6"/>

  <visual>
    <global offwidth="1280" offheight="720"/>
    <map znear="0.002" zfar="60"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.25 0.25 0.25" diffuse="0.25 0.25 0.25" specular="0.05 0.05 0.05"/>
  </visual>

  <asset>
    <!-- Light gray floor, 0.5 m checker squares with darker grid lines. -->
    <texture name="floor_grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.8 0.8 0.8" rgb2="0.7 0.7 0.7" mark="edge" markrgb="0.5 0.5 0.5"/>
    <material name="floor_mat" texture="floor_grid" texrepeat="1 1" texuniform="true"
              reflectance="0"/>
    <material name="obstacle_mat" rgba="0.85 0.35 0.1 1" specular="0.2"/>
  </asset>

  <worldbody>
    <light name="sun" directional="true" pos="0 0 10" dir="0.2 0.3 -1"
           diffuse="0.45 0.45 0.45" specular="0.1 0.1 0.1" castshadow="true"/>
    <light name="fill" directional="true" pos="0 0 10" dir="-0.3 -0.2 -1"
           diffuse="0.15 0.15 0.15" specular="0 0 0" castshadow="false"/>

    <!-- Arena floor, 10 m x 10 m (half sizes 5 5). -->
    <geom name="floor" type="plane" size="5 5 0.05" material="floor_mat"/>

    <!-- Top-down camera: looks along -z, image up = +y, image right = +x.
         At 12.5 m with fovy 45 the view spans y in [-5.2, 5.2]. -->
    <camera name="top" pos="0 0 12.5" xyaxes="1 0 0 0 1 0" fovy="45"/>

    <!-- Example obstacles: radius 0.3 m, half-height 0.1 m, resting on the
         floor (centre z = 0.1). Clear of the robot's start (origin) by more
         than 0.3 + R(0.09) + the paper's lambda_a = 0.4. -->
    <geom name="obstacle_0" type="cylinder" size="0.3 0.1" pos="1.8 0.9 0.1" material="obstacle_mat"/>
    <geom name="obstacle_1" type="cylinder" size="0.3 0.1" pos="-1.2 1.6 0.1" material="obstacle_mat"/>
    <geom name="obstacle_2" type="cylinder" size="0.3 0.1" pos="0.4 -1.8 0.1" material="obstacle_mat"/>
    <geom name="obstacle_3" type="cylinder" size="0.3 0.1" pos="-2.0 -1.0 0.1" material="obstacle_mat"/>
    <geom name="obstacle_4" type="cylinder" size="0.3 0.1" pos="2.6 2.2 0.1" material="obstacle_mat"/>
  </worldbody>

  <include file="jetbot_robot.xml"/>
  <include file="stylus.xml"/>
</mujoco>
