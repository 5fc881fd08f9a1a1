# One mission waypoint, either geographic or in local metres east/north of the datum.
uint8 FRAME_GEOGRAPHIC=0  # latitude / longitude (WGS84) are used
uint8 FRAME_LOCAL=1       # east / north are used, relative to the navigator's datum

uint8 frame        # one of the constants above
float64 latitude   # [deg], WGS84, north positive
float64 longitude  # [deg], WGS84, east positive
float64 east       # [m] east of the datum (local frame)
float64 north      # [m] north of the datum (local frame)
