"""Chapter 12: UR5 teleoperation: operator recordings as ROS 2 bags, the NAF agent, and the
experiments against the MPC."""
