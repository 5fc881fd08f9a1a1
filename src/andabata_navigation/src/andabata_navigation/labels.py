"""Label constants of andabata_msgs (never retyped), under short names for the core modules.

Only the generated message classes are imported (no rospy), so the core stays ROS-free.
"""
from andabata_msgs.msg import PointLabel, PolarTraversabilityMap

POINT_NONE = PointLabel.NONE
POINT_TRAVERSABLE = PointLabel.TRAVERSABLE
POINT_NONTRAVERSABLE = PointLabel.NONTRAVERSABLE
POINT_INDEFINITE = PointLabel.INDEFINITE
POINT_NO_RETURN = PointLabel.NO_RETURN

CELL_EMPTY = PolarTraversabilityMap.EMPTY
CELL_TRAVERSABLE = PolarTraversabilityMap.TRAVERSABLE
CELL_NONTRAVERSABLE = PolarTraversabilityMap.NONTRAVERSABLE
CELL_INDEFINITE = PolarTraversabilityMap.INDEFINITE
