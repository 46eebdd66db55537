"""KTH wear model (docs/design.md §5): Jendel's wear map, local Archard wear on the FASTSIM
grid, patch aggregation and circumferential accumulation. See docs/wear_and_etc.md."""

from tramwear_cli.wear.circumferential import (
    DEFAULT_N_BINS,
    CircumferentialWear,
    accumulate_arc_kernel,
    bin_centres_rad,
)
from tramwear_cli.wear.coefficient import wear_coefficient, wear_coefficient_kernel, wear_coefficient_params_kernel
from tramwear_cli.wear.kth import PatchWear, patch_wear, patch_wear_kernel, patch_wear_params_kernel
from tramwear_cli.wear.wear_map import (
    DEFAULT_HARDNESS_PA,
    DEFAULT_WEAR_MAP,
    DEFAULT_WEAR_PARAMS,
    DEFAULT_WHEEL_HARDNESS_HB,
    WearMap,
)

__all__ = [
    "DEFAULT_HARDNESS_PA",
    "DEFAULT_N_BINS",
    "DEFAULT_WEAR_MAP",
    "DEFAULT_WEAR_PARAMS",
    "DEFAULT_WHEEL_HARDNESS_HB",
    "CircumferentialWear",
    "PatchWear",
    "WearMap",
    "accumulate_arc_kernel",
    "bin_centres_rad",
    "patch_wear",
    "patch_wear_kernel",
    "patch_wear_params_kernel",
    "wear_coefficient",
    "wear_coefficient_kernel",
    "wear_coefficient_params_kernel",
]
