"""The GPS receiver model (no ROS): truth + white Gaussian noise, quantised to the receiver's
resolution in local east/north metres, then turned into latitude/longitude by the stack's one
geodesy (andabata_navigation.waypoints: geographiclib's WGS84 geodesics), so that the simulator
and the navigation agree on where a reading is.
"""
import numpy as np

from andabata_navigation.waypoints import Geo, local_to_geo


def quantise(value, resolution):
    """Round to the receiver's resolution (resolution <= 0: no quantisation)."""
    if resolution <= 0:
        return value
    return float(np.round(value / resolution) * resolution)


class GpsModel:
    """Truth + white Gaussian noise, then quantised to the horizontal resolution."""

    def __init__(self, lat0, lon0, alt0, noise_std, resolution, altitude_noise_std, rng):
        self.datum = Geo(lat0, lon0)
        self.alt0 = alt0
        self.noise_std = noise_std
        self.resolution = resolution
        self.altitude_noise_std = altitude_noise_std
        self.rng = rng

    def measure(self, x, y, z):
        """True position [m] -> (latitude, longitude, altitude, horizontal variance [m^2])."""
        e = quantise(x + self.rng.normal(0.0, self.noise_std), self.resolution)
        n = quantise(y + self.rng.normal(0.0, self.noise_std), self.resolution)
        alt = quantise(self.alt0 + z + self.rng.normal(0.0, self.altitude_noise_std),
                       self.resolution)
        fix = local_to_geo(self.datum, e, n)
        var = self.noise_std ** 2 + self.resolution ** 2 / 12.0
        return fix.latitude, fix.longitude, alt, var
