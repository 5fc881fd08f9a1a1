# Parameters of the perception nodes (loaded by launch/perception.launch), SI units.
scan_assembler:
  fixed_frame: odom          # gravity-aligned frame the levelled clouds are expressed in
  joint_name: laser_rotation # continuous joint that spins the 2D scanner
  tf_wait: 1.0               # s of wall time a scan waits for its TF / joint angle before it is dropped (sim time dropped scans when a loaded machine delayed TF)
  expect_labels: false       # true in training: each scan waits for its ground_truth/scan_labels
  label_wait: 1.0            # s of wall time a scan waits for its labels when expect_labels is true
  publish_partial: false     # publish the half turn the node started in (incomplete 3D scan)
  min_scans: 60              # 2D scans a half turn needs to be published (132 at 3.3 s and 40 Hz)
  max_scans: 400             # 2D scans after which an unfinished half turn is discarded (laser_rotation stalled)
  diagnostics:               # /diagnostics: a rate outside [min, max] -> WARN, measured over `window` updates (~1 s each)
    scan_rate: [20.0, 80.0]  # Hz: 2D scans in (40 Hz)
    cloud_rate: [0.15, 0.6]  # Hz: points/levelled out (a half turn per 3.3 s)
    window: 10
  # No-return regions (points/no_return): beams aimed below the horizon that came back empty
  # although, from the beam's own levelled pose, they should have met the ground within
  # max_distance. The ground ahead is the line through the returns before the gap in the same 2D scan.
  no_return:
    min_depression: 0.05     # rad: a beam must aim at least this far below the horizon (2.9 deg)
    max_distance: 4.0        # m: horizontal distance to the expected ground hit (the simulator's returns fade from 2.8 m on: grazing incidence > 75 deg)
    fit_length: 1.0          # m: the ground line is fitted to the returns of the same 2D scan this far (horizontally) before the gap...
    min_fit_points: 5        # ...at least this many of them...
    max_ground_slope: 0.35   # rad: ...and must be no steeper than this (20 deg; steeper = an obstacle's face: no expected ground)
    shore_tolerance: 0.3     # m: a gap counts only once a later return of the scan lies this close in height to that line (the far shore; else: a crest's shadow, the end of sight)
    ground_radius: 3.0       # m: before a scan's first returns, the ground plane is the median z of the returns this close (horizontally) to the scan centre...
    min_ground_points: 200   # ...and below it, if at least this many
    open_rows: 3             # px (2D scans): height of the morphological opening that removes isolated dropouts
    open_cols: 3             # px (beams, 0.25 deg each): its width
    min_pixels: 40           # px: smallest 8-connected region reported (a 1 m puddle 3 m away: ~900 px)

feature_extractor:
  sensor_frame: laser_link   # the scan centre is this frame's origin at the cloud's stamp
  tf_wait: 1.0               # s: wait for the scan centre's TF, then drop the cloud
  neighbours: 5              # k nearest neighbours of a point (the point itself not counted)
  search_radius: 0.5         # m: neighbours must lie this close, else the point is indefinite
  max_range: 12.0            # m: only points closer than this to the scan centre are classified
  max_points: 500000         # a points/levelled cloud with more is dropped (a half turn has ~50,000)
  threads: 2                 # OpenMP threads over the points (the robot's two cores), 0 = OpenMP default
  search_backend: nanoflann  # k-NN search behind pcl::search::Search: kdtree (PCL's FLANN), octree (PCL's), nanoflann (fastest, README)
  octree_resolution: 0.1     # m: side of the octree's leaf voxels (octree backend only; 0.1 was its fastest on the fixture, README)
  context_radius: 1.0        # m: context_* features: lowest / highest point over the grid cells this far around a point...
  context_cell: 0.25         # m: ...cells of this side
  # The three features chosen by the ablation plus context_height_range (issue 12's forward
  # selection, README); the cloud declares them in Feature order.
  features: [normal_verticality, height_range, height_above_sensor, context_height_range]
  diagnostics:               # points/features rate outside [min, max] -> WARN (over `window` updates, ~1 s each)
    rate: [0.15, 0.6]        # Hz: a cloud per half turn of 3.3 s
    window: 10

traversability_classifier:
  model: models/traversability_forest.pkl.gz  # relative to the package
  training_data: data/training_data.npz       # refits the model if scikit-learn's version differs
  n_jobs: 1                  # threads for the trees' predictions (2 cost more than they save: sizing table)
  diagnostics:               # points/classified rate outside [min, max] -> WARN (over `window` updates, ~1 s each)
    rate: [0.15, 0.6]        # Hz: a cloud per half turn of 3.3 s
    window: 10
  no_return_wait: 0.5        # s of wall time a classified cloud waits for points/no_return of its stamp (sent right after points/levelled, so normally there already), then goes out without
