"""ROS-free core of andabata_evaluate: the grid of runs, running it on Dask, the results table
and its summary, the Optuna study's search space and score. No module here imports rospy."""
