# Ground-truth labels for every beam of one sensor_msgs/LaserScan (simulation only,
# published on ground_truth/scan_labels). Training and evaluation only: no navigation
# node may subscribe to it.
std_msgs/Header header  # same stamp and frame_id (laser_link) as the scan it labels
uint8[] labels          # PointLabel constant per beam, same length and order as scan.ranges
uint8[] object_classes  # ObjectClass constant per beam, same length and order as scan.ranges
