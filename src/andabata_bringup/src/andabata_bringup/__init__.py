"""ROS-free core of andabata_bringup: mission outcome, metrics and the mission report."""
