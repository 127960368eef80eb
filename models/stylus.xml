<!--
  conav virtual haptic stylus, standing in for a 3D Systems Geomagic Touch
  (ex Phantom Omni), for MuJoCo 2.2.2. Loadable alone and <include>able
  (scene.xml): it has no <option>, no floor and no contacts, so including it
  changes nothing else in a model. Alone it runs at MuJoCo's default
  2 ms / Euler, which is stable for it; in scene.xml it runs at 1 ms.

  Mapping (design brief, "Facts to build on"): forward/back of the stylus
  (joint stylus_x, + = forward) <-> linear velocity v; left/right (joint
  stylus_y, + = left) <-> angular velocity omega (+ = counter-clockwise).

  Figures from the Geomagic Touch spec sheet (3D Systems): workspace
  ~160 W x 120 H x 70 D mm, maximum exertable force 3.3 N (0.88 N
  continuous), backdrive friction < 0.26 N. Tip mass: ~45 g, the apparent
  tip mass quoted for the Phantom Omni, assumed for the Touch.

  Quirk: the Touch's forward/back travel (its 70 mm depth) is shorter than
  the +/-0.08 m used for stylus_x here; the brief asked for a symmetric
  +/-0.08 m (160 mm width) on both axes. For the physical depth, set
  stylus_x range="-0.035 0.035".

  Gravity does not matter: both slides are horizontal and the base is fixed,
  so gravity acts only across the joints (no gravcomp needed; the body
  attribute gravcomp does not exist in 2.2.2 anyway).
-->
<mujoco model="stylus">
  <default>
    <default class="stylus">
      <!-- contype=conaffinity=0: never collides. group 3: hidden in default
           renderings (MuJoCo shows geom groups 0-2), toggle it to look. -->
      <geom contype="0" conaffinity="0" group="3"/>
      <!-- Centring spring k = 50 N/m: the Touch's full 3.3 N holds the
           stylus 66 mm off centre, inside the 80 mm limit, so every
           feedback force the device can exert shows as a displacement;
           1 N of hand force -> 20 mm. Damping 3.0 N.s/m = 2 sqrt(k m),
           critical for the 45 g tip (settles in ~0.15 s, no overshoot). -->
      <!-- solreflimit 0.004 (default 0.02): a stiffer end stop; a 10 N
           slam then overshoots 0.08 m by < 4 mm and rests 0.2 mm past it
           (default: 18 mm and 2.6 mm). -->
      <joint type="slide" limited="true" range="-0.08 0.08"
             stiffness="50" springref="0" damping="3.0" solreflimit="0.004 1"/>
      <!-- Forces, in newtons, on the slide joints. -->
      <motor gear="1" ctrllimited="true"/>
    </default>
  </default>

  <asset>
    <material name="stylus_base_mat" rgba="0.15 0.15 0.18 1"/>
    <material name="stylus_rail_mat" rgba="0.55 0.55 0.6 1"/>
    <material name="stylus_tip_mat" rgba="0.9 0.75 0.1 1"/>
  </asset>

  <worldbody>
    <!-- Off the arena (scene floor spans +/-5 m), out of the top camera's
         view, 0.5 m up. Fixed base: no joint. -->
    <body name="stylus_base" pos="0 -7 0.5" childclass="stylus">
      <!-- Base geoms keep the default density: the base is fixed, so their
           mass only keeps the compiler happy (a body whose geoms are all
           massless is refused: "body mass is too small"). -->
      <geom name="stylus_plate" type="box" size="0.1 0.1 0.005" pos="0 0 -0.02"
            material="stylus_base_mat"/>
      <geom name="stylus_rail_x" type="box" size="0.08 0.004 0.003" pos="0 0 -0.012"
            material="stylus_rail_mat"/>
      <site name="stylus_origin" pos="0 0 0" size="0.004" rgba="1 0 0 1" group="3"/>
      <body name="stylus_carriage">
        <joint name="stylus_x" axis="1 0 0"/>
        <!-- Nearly massless carriage: the x axis moves 46 g, the y axis 45 g. -->
        <geom name="stylus_rail_y" type="box" size="0.004 0.08 0.003" pos="0 0 -0.006"
              mass="0.001" material="stylus_rail_mat"/>
        <body name="stylus_tip">
          <joint name="stylus_y" axis="0 1 0"/>
          <geom name="stylus_tip_geom" type="sphere" size="0.01" mass="0.045"
                material="stylus_tip_mat"/>
          <geom name="stylus_pen" type="capsule" fromto="0 0 0 0 0 0.06" size="0.004"
                mass="0" material="stylus_base_mat"/>
          <site name="stylus_tip_site" pos="0 0 0" size="0.005" rgba="1 1 1 1" group="3"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- Rendered feedback force (the device's motors): Touch max 3.3 N. -->
    <motor name="stylus_fx" joint="stylus_x" class="stylus" ctrlrange="-3.3 3.3"/>
    <motor name="stylus_fy" joint="stylus_y" class="stylus" ctrlrange="-3.3 3.3"/>
    <!-- The operator's hand pushing the stylus, same joints. +/-10 N is
         more than a relaxed grip needs; it lets a pilot overpower the
         feedback and reach the limits. -->
    <motor name="hand_fx" joint="stylus_x" class="stylus" ctrlrange="-10 10"/>
    <motor name="hand_fy" joint="stylus_y" class="stylus" ctrlrange="-10 10"/>
  </actuator>

  <sensor>
    <jointpos name="stylus_x_pos" joint="stylus_x"/>
    <jointpos name="stylus_y_pos" joint="stylus_y"/>
    <jointvel name="stylus_x_vel" joint="stylus_x"/>
    <jointvel name="stylus_y_vel" joint="stylus_y"/>
  </sensor>
</mujoco>
