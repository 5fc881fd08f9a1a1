# Evaluation and training tools only (never part of the runtime stack), SI units.
label_recorder:
  clouds: 20                 # 3D scans compared per run, after the skipped ones
  skip: 1                    # first 3D scans ignored (the robot settles on its wheels)
  robot_frame: base_link     # distances are horizontal, from this frame's origin at the cloud's stamp
