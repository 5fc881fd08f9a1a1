"""ROS-free core of andabata_navigation."""
