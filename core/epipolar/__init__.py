"""Epipolar curves between two images: computation, straightness, conjugacy, rigorous model."""

from .curves import EpipolarCurves, compute_epipolar_curves, conjugacy, height_samples, straightness

__all__ = ["EpipolarCurves", "compute_epipolar_curves", "conjugacy", "height_samples", "straightness"]
