"""ROS-free Python core of andabata_perception: cloud arrays, the traversability forest, training."""
