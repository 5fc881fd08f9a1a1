# Polar traversability map of the paper (section 4.2): world-aligned sectors x annuli,
# centred at the robot's position when the map was built.
uint8 EMPTY=0           # no point fell in the cell (white)
uint8 TRAVERSABLE=1     # more than 85 % traversable points (green)
uint8 NONTRAVERSABLE=2  # at least 15 % nontraversable points (red)
uint8 INDEFINITE=3      # anything else (grey)

std_msgs/Header header       # frame_id: odom; stamp: sim time the map was built
uint32 scan_id               # sequence number of the 3D scan the map comes from
uint8 map_index              # 0, 1 or 2: which of the three maps of that scan
time scan_stamp              # start of acquisition of that 3D scan
geometry_msgs/Point center   # map centre = robot position in header.frame_id [m]
uint16 num_sectors           # number of sectors (32)
float64 sector_width         # [rad]; sector i spans [i, i+1) * sector_width ccw from east (+x)
float64[] radii              # annulus boundaries r_1 .. r_{A+1} [m]; num_annuli A = len(radii) - 1
uint8[] labels               # cell labels, row-major: index = sector * num_annuli + annulus,
                             # annulus 0 is the innermost ring [r_1, r_2)
uint32[] point_counts        # all classified points per cell, same layout
uint32[] traversable_counts  # traversable points per cell, same layout
uint32[] nontraversable_counts  # nontraversable points per cell, same layout
