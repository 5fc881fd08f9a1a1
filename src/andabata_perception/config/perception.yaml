# Parameters of the perception nodes (loaded by launch/perception.launch), SI units.
scan_assembler:
  fixed_frame: odom          # gravity-aligned frame the levelled clouds are expressed in
  joint_name: laser_rotation # continuous joint that spins the 2D scanner
  tf_wait: 1.0               # s of wall time a scan waits for its TF / joint angle before it is dropped (sim time dropped scans when a loaded machine delayed TF)
  expect_labels: false       # true in training: each scan waits for its ground_truth/scan_labels
  label_wait: 1.0            # s of wall time a scan waits for its labels when expect_labels is true
  publish_partial: false     # publish the half turn the node started in (incomplete 3D scan)
  min_scans: 60              # 2D scans a half turn needs to be published (132 at 3.3 s and 40 Hz)

feature_extractor:
  sensor_frame: laser_link   # the scan centre is this frame's origin at the cloud's stamp
  tf_wait: 1.0               # s: wait for the scan centre's TF, then drop the cloud
  neighbours: 5              # k nearest neighbours of a point (the point itself not counted)
  search_radius: 0.5         # m: neighbours must lie this close, else the point is indefinite
  max_range: 12.0            # m: only points closer than this to the scan centre are classified
  threads: 2                 # OpenMP threads over the points (the robot's two cores), 0 = OpenMP default
  search_backend: nanoflann  # k-NN search behind pcl::search::Search: kdtree (PCL's FLANN), octree (PCL's), nanoflann (fastest, README)
  octree_resolution: 0.1     # m: side of the octree's leaf voxels (octree backend only; 0.1 was its fastest on the fixture, README)
  # The three features chosen by the ablation (README); the cloud declares them in Feature order.
  features: [normal_verticality, height_range, height_above_sensor]

traversability_classifier:
  model: models/traversability_forest.pkl.gz  # relative to the package
  training_data: data/training_data.npz       # refits the model if scikit-learn's version differs
  n_jobs: 1                  # threads for the trees' predictions (2 cost more than they save: sizing table)
