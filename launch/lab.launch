<!-- The lab, everything real: the Jetbot over WiFi (its driver subscribes to a
     Twist topic), its pose from OptiTrack through vrpn_client_ros, and a
     Geomagic Touch through omni_common's omni_state. Start roscore, the VRPN
     client, the Jetbot driver and omni_state first (docs/ros.md).
       roslaunch conav lab.launch scenario:=$(pwd)/configs/scenarios/showcase_gap.yaml out:=$(pwd)/out/lab-gap-1
     record:=true also records the pose, stylus, command and force topics with rosbag. -->
<launch>
  <arg name="config" default="$(find conav)/configs/paper.yaml"/>
  <arg name="scenario"/>
  <arg name="out"/>
  <arg name="pose_topic" default="/vrpn_client_node/jetbot/pose"/>
  <arg name="pose_publisher" default=""/>
  <arg name="cmd_topic" default="/jetbot/cmd_vel"/>
  <arg name="cmd_rate" default="100"/>
  <arg name="stylus_topic" default="/phantom/pose"/>
  <arg name="stylus_publisher" default=""/>
  <arg name="force_topic" default="/phantom/force_feedback"/>
  <arg name="rt_priority" default="80"/>
  <arg name="extra" default=""/>
  <arg name="record" default="false"/>
  <arg name="bag" default="$(arg out)/lab.bag"/>

  <node name="conav_ros" pkg="conav" type="conav-ros" output="screen" required="true"
        args="--config $(arg config) --scenario $(arg scenario) --out $(arg out)
              --plant ros --operator ros-haptic
              --pose-topic $(arg pose_topic) --cmd-topic $(arg cmd_topic) --cmd-rate $(arg cmd_rate)
              --stylus-topic $(arg stylus_topic) --force-topic $(arg force_topic)
              --rt-priority $(arg rt_priority) --wait-timeout 30 $(arg extra)
              --pose-publisher '$(arg pose_publisher)' --stylus-publisher '$(arg stylus_publisher)'"/>

  <node if="$(arg record)" name="conav_record" pkg="rosbag" type="record" output="screen"
        args="-O $(arg bag) $(arg pose_topic) $(arg stylus_topic) $(arg cmd_topic) $(arg force_topic) /conav/markers /tf"/>
</launch>
