<?xml version="1.0"?>
<package format="3">
  <name>andabata_evaluate</name>
  <version>0.1.0</version>
  <description>Andabata evaluation at scale: grids of run_mission missions on Dask distributed
    (andabata_evaluate), an Optuna study of the navigation parameters (andabata_tune), the
    scaling benchmark.</description>
  <maintainer email="andabata@example.org">Andabata developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>
  <exec_depend>andabata_bringup</exec_depend>
  <build_depend>andabata_description</build_depend>  <!-- andabata_install_python -->
  <exec_depend>andabata_bullet_sim</exec_depend>
  <exec_depend>andabata_navigation</exec_depend>
  <exec_depend>python3-dask</exec_depend>
  <exec_depend>python3-distributed</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-optuna</exec_depend>
  <exec_depend>python3-pandas</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rosbash</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
