"""Track geometry (curve offsets in the track-following frame) and operating speed."""

from tramwear_cli.track.curve import curvature, rail_offsets, rail_offsets_kernel
from tramwear_cli.track.speed import DEFAULT_LATERAL_ACCELERATION_MPS2, curving_speed_mps, kmh_to_mps, mps_to_kmh

__all__ = ["DEFAULT_LATERAL_ACCELERATION_MPS2", "curvature", "curving_speed_mps", "kmh_to_mps", "mps_to_kmh",
           "rail_offsets", "rail_offsets_kernel"]
