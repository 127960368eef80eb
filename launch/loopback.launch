<!-- Everything simulated on ROS, step 1 of the lab's ladder and the loopback
     test's set-up: a unicycle robot behind a 120 Hz motion-capture stream
     (conav_ros_sim_robot), the virtual pilot's hand on a Geomagic Touch driver's
     topics (conav_ros_sim_stylus), and conav-ros between them.
       roslaunch conav loopback.launch out:=$(pwd)/out/loopback -->
<launch>
  <arg name="config" default="$(find conav)/configs/paper.yaml"/>
  <arg name="scenario" default="$(find conav)/configs/scenarios/showcase_gap.yaml"/>
  <arg name="out"/>
  <arg name="rt_priority" default="0"/>
  <arg name="record" default="false"/>
  <arg name="bag" default="$(arg out)/loopback.bag"/>

  <node name="sim_robot" pkg="conav" type="conav_ros_sim_robot" output="log"
        args="--config $(arg config) --scenario $(arg scenario) --out $(arg out)/robot --rt-priority $(arg rt_priority)"/>
  <node name="sim_stylus" pkg="conav" type="conav_ros_sim_stylus" output="log"
        args="--config $(arg config) --scenario $(arg scenario) --out $(arg out)/stylus --rt-priority $(arg rt_priority)"/>
  <node name="conav_ros" pkg="conav" type="conav-ros" output="screen" required="true"
        args="--config $(arg config) --scenario $(arg scenario) --out $(arg out)/conav --rt-priority $(arg rt_priority)
              --wait-timeout 20 --timeout 30"/>

  <node if="$(arg record)" name="conav_record" pkg="rosbag" type="record" output="screen"
        args="-O $(arg bag) robot/pose phantom/pose cmd_vel phantom/force_feedback /conav/markers /tf"/>
</launch>
