# Class of the simulated thing a laser beam hit (ground truth, simulation only).
uint8 NONE=0       # no return
uint8 GROUND=1     # terrain (heightmap or flat plane)
uint8 ROCK=2
uint8 TRUNK=3      # tree trunk
uint8 CANOPY=4     # tree canopy (overhanging foliage)
uint8 GRASS=5      # tall grass patch
uint8 FENCE=6
uint8 BARRIER=7
uint8 PUDDLE=8     # water: never returns, kept for completeness
uint8 DITCH=9      # walls and floor of a ditch
uint8 BOX=10       # plain box primitive
uint8 CYLINDER=11  # plain cylinder primitive
uint8 ROBOT=12     # the robot itself (should never be hit: blind wedge)
uint8 WALKER=13    # a walking person (moving capsule)

uint8 object_class  # one of the constants above
