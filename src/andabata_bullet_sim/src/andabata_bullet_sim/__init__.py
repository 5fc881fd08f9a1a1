"""ROS-free core of andabata_bullet_sim."""
