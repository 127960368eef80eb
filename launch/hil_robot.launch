<!-- Hardware in the loop, step 3 of the lab's ladder: the real Jetbot under the
     virtual pilot of eq. 9 (no person at risk), with the watchdog on the
     motion-capture stream. Start roscore, the VRPN client and the Jetbot driver.
       roslaunch conav hil_robot.launch scenario:=$(pwd)/configs/scenarios/showcase_gap.yaml out:=$(pwd)/out/pilot-1 -->
<launch>
  <arg name="config" default="$(find conav)/configs/paper.yaml"/>
  <arg name="scenario"/>
  <arg name="out"/>
  <arg name="operator" default="pilot"/>
  <arg name="pose_topic" default="/vrpn_client_node/jetbot/pose"/>
  <arg name="pose_publisher" default=""/>
  <arg name="cmd_topic" default="/jetbot/cmd_vel"/>
  <arg name="cmd_rate" default="100"/>
  <arg name="rt_priority" default="80"/>
  <arg name="extra" default=""/>
  <arg name="record" default="false"/>
  <arg name="bag" default="$(arg out)/pilot.bag"/>

  <node name="conav_ros" pkg="conav" type="conav-ros" output="screen" required="true"
        args="--config $(arg config) --scenario $(arg scenario) --out $(arg out)
              --plant ros --operator $(arg operator)
              --pose-topic $(arg pose_topic) --pose-publisher '$(arg pose_publisher)'
              --cmd-topic $(arg cmd_topic) --cmd-rate $(arg cmd_rate)
              --rt-priority $(arg rt_priority) --wait-timeout 30 $(arg extra)"/>

  <node if="$(arg record)" name="conav_record" pkg="rosbag" type="record" output="screen"
        args="-O $(arg bag) $(arg pose_topic) $(arg cmd_topic) /conav/markers /tf"/>
</launch>
