# omni_msgs/OmniFeedback, as the Geomagic Touch (Phantom Omni) ROS drivers
# define it (omni_common's omni_state node subscribes to <omni_name>/force_feedback).
# force: the force to render at the stylus tip (N), in the driver's pose frame
# (x right, y away from the user, z up for omni_state). position: the driver's
# lock position (m); conav-ros sends the current stylus position.
geometry_msgs/Vector3  force
geometry_msgs/Vector3  position
