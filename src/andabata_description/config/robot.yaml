# Andabata's drive, shared by the simulator (tread setpoints) and the navigation
# (odometry, steering saturation). Geometry lives in urdf/andabata.urdf, not here.
robot:
  y_icr: 0.45                   # [m] lateral position of the instantaneous centres of rotation (eqs. 1-4)
  v_max: 0.68                   # [m/s] maximum tread speed (eqs. 5-6)
  tread_time_constant: 0.035    # [s] first-order response of the tread speeds
  wheel_radius: 0.10            # [m] must equal the URDF's wheel collision radius
