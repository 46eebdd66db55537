"""Index constants shared by the simulation kernels and their Python wrappers.

The kernels write per-patch and per-wheel results into preallocated arrays; these constants
name the slots (the scalar inputs are named fields of ``bundles.Params``).
"""

# --- friction method (``bundles.Params.friction_method``) ---------------------------------
FASTSIM_FORCES = 0   # FASTSIM's creep forces
POLACH_FORCES = 1    # Polach's creep forces (FASTSIM only for the spin moment and the wear fields)

# --- per-patch record (patch[w, k, ...]) ---------------------------------------------------
K_NORMAL = 0         # normal force N, N
K_A = 1              # semi-axis along rolling, m
K_B = 2              # semi-axis across, m
K_XI_X = 3           # longitudinal creepage
K_XI_Y = 4           # lateral creepage
K_PHI = 5            # spin creepage, 1/m
K_FX = 6             # creep force along x_c on the wheel, N
K_FY = 7             # creep force along y_c on the wheel, N
K_MZ = 8             # spin moment about n on the wheel, N m
K_DELTA = 9          # contact angle, rad
K_S_WHEEL = 10       # lateral position on the wheel profile, m
K_S_RAIL = 11        # lateral position on the rail profile, m
K_RADIUS = 12        # rolling radius incl. OOR, m
K_X_LEAD = 13        # longitudinal position of the contact point (forward of wheel centre), m
K_WEAR_DEPTH = 14    # radial wear depth per passage (normal depth / cos delta), m; 0 on the flank
K_X_WEAR = 15        # longitudinal position of the maximum wear, m
K_PENETRATION = 16   # normal penetration incl. OOR, m
K_PRESSURE = 17      # max Hertz pressure, Pa
K_SIZE = 18

# --- per-wheel statistics over the recording window (stats[w, ...]) -----------------------
S_COUNT = 0          # samples
S_N_SUM = 1          # sum of the wheel's total normal force
S_N_MIN = 2
S_N_MAX = 3
S_XI_X_SUM = 4       # sum of the force-weighted mean creepages
S_XI_Y_SUM = 5
S_PHI_SUM = 6
S_PATCH_SUM = 7
S_PATCH_MAX = 8
S_RADIUS_SUM = 9     # sum of the force-weighted rolling radius
S_SIZE = 10

# --- kernel status ---------------------------------------------------------------------------
STATUS_OK = 0
STATUS_NAN = 1
STATUS_LOSS_OF_CONTACT = 2
STATUS_WHEEL_CLIMB = 3
STATUS_RUNAWAY = 4

STATUS_REASONS = {
    STATUS_OK: "",
    STATUS_NAN: "numerical failure: the state became NaN or infinite",
    STATUS_LOSS_OF_CONTACT: "loss of contact: a wheel lost all contact with its rail for longer than the limit",
    STATUS_WHEEL_CLIMB: "wheel climb: the Y/Q ratio of a wheel, averaged over the climb distance, exceeded the Nadal limit",
    STATUS_RUNAWAY: "runaway: a displacement left the range of the small-rotation model (> 0.5 m or 0.5 rad)",
}
