# Point classes shared by the simulator's ground truth, the classifier and the polar map.
# Clouds carry them in a point field named `label` (PointField.UINT32, as pcl::PointXYZL).
uint8 NONE=0            # no label (no return, or not classified)
uint8 TRAVERSABLE=1     # ground the robot can drive on
uint8 NONTRAVERSABLE=2  # obstacle or terrain too steep
uint8 INDEFINITE=3      # fewer than five neighbours within the search radius
uint8 NO_RETURN=4       # no return where a beam aimed below the horizon should have met the ground
                        # (water, very dark ground, a drop-off): a point on the expected ground;
                        # never traversable

uint8 label             # one of the constants above
