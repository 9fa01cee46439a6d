"""Measurements on simulated time series, shared by the tests."""
import numpy as np


def period(t, z):
    """Mean period from the upward zero crossings of z about its mean (linear interpolation)."""
    c = z - z.mean()
    i = np.flatnonzero((c[:-1] < 0) & (c[1:] >= 0))
    return np.diff(t[i] - c[i] * (t[i + 1] - t[i]) / (c[i + 1] - c[i])).mean()
