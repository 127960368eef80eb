<!-- Hardware in the loop, step 2 of the lab's ladder: the real Geomagic Touch in a
     person's hand drives the simulated Jetbot (MuJoCo) at 1 kHz on the wall clock.
     No robot moves. The simulated robot's pose goes out on conav/sim_pose (never
     the motion-capture topic) and the guidance on conav/markers for RViz.
       roslaunch conav hil_haptic.launch scenario:=$(pwd)/configs/scenarios/showcase_gap.yaml out:=$(pwd)/out/hil-1 -->
<launch>
  <arg name="config" default="$(find conav)/configs/paper.yaml"/>
  <arg name="scenario"/>
  <arg name="out"/>
  <arg name="plant" default="mujoco"/>
  <arg name="stylus_topic" default="/phantom/pose"/>
  <arg name="stylus_publisher" default=""/>
  <arg name="force_topic" default="/phantom/force_feedback"/>
  <arg name="sim_pose_topic" default="conav/sim_pose"/>
  <arg name="rt_priority" default="80"/>
  <arg name="extra" default=""/>
  <arg name="record" default="false"/>
  <arg name="bag" default="$(arg out)/hil.bag"/>
  <arg name="rviz" default="false"/>

  <node name="conav_ros" pkg="conav" type="conav-ros" output="screen" required="true"
        args="--config $(arg config) --scenario $(arg scenario) --out $(arg out)
              --plant $(arg plant) --operator ros-haptic --sim-pose-topic $(arg sim_pose_topic)
              --stylus-topic $(arg stylus_topic) --force-topic $(arg force_topic)
              --stylus-publisher '$(arg stylus_publisher)' --rt-priority $(arg rt_priority) --wait-timeout 30 $(arg extra)"/>

  <node if="$(arg record)" name="conav_record" pkg="rosbag" type="record" output="screen"
        args="-O $(arg bag) $(arg stylus_topic) $(arg force_topic) $(arg sim_pose_topic) /conav/markers /tf"/>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(find conav)/launch/conav.rviz"/>
</launch>
