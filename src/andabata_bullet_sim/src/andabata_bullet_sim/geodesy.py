"""Local east/north metres <-> WGS84 latitude/longitude around a datum, and the GPS model.

A tangent-plane approximation with the ellipsoid's radii of curvature at the datum: over a
few hundred metres its error is far below the receiver's 1 m resolution.
"""
import math

import numpy as np

WGS84_A = 6378137.0
WGS84_E2 = 6.69437999014e-3


def _radii(lat_deg):
    s = math.sin(math.radians(lat_deg))
    w = math.sqrt(1.0 - WGS84_E2 * s * s)
    meridian = WGS84_A * (1.0 - WGS84_E2) / w ** 3
    normal = WGS84_A / w
    return meridian, normal


def local_to_geographic(east, north, lat0, lon0):
    """(east, north) [m] of the datum -> (latitude, longitude) [deg]."""
    m, n = _radii(lat0)
    lat = lat0 + math.degrees(north / m)
    lon = lon0 + math.degrees(east / (n * math.cos(math.radians(lat0))))
    return lat, lon


def geographic_to_local(lat, lon, lat0, lon0):
    """(latitude, longitude) [deg] -> (east, north) [m] of the datum."""
    m, n = _radii(lat0)
    north = math.radians(lat - lat0) * m
    east = math.radians(lon - lon0) * n * math.cos(math.radians(lat0))
    return east, north


def quantise(value, resolution):
    """Round to the receiver's resolution (resolution <= 0: no quantisation)."""
    if resolution <= 0:
        return value
    return float(np.round(value / resolution) * resolution)


class GpsModel:
    """Truth + white Gaussian noise, then quantised to the horizontal resolution."""

    def __init__(self, lat0, lon0, alt0, noise_std, resolution, altitude_noise_std, rng):
        self.lat0, self.lon0, self.alt0 = lat0, lon0, alt0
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
        lat, lon = local_to_geographic(e, n, self.lat0, self.lon0)
        var = self.noise_std ** 2 + self.resolution ** 2 / 12.0
        return lat, lon, alt, var
