# Smoke test for CI and a first try: the r60 baseline with a few orders, one excited wheel
# and a short run (one revolution). Its numbers are not converged; use scenarios/r60.yaml for results.
name: smoke
description: Few orders, short settling and one revolution; checks that the chain runs.
base:
  track:      {curve_radius_m: 60}
  operation:  {lateral_acceleration_mps2: 0.65}
  vehicle:    {flexibility: D, wheelset: irw}
  contact:    {friction: I}
  excitation: {orders: [3, 12, 25], wheels: [front_outer]}
  solver:     {transient_s: 0.1, revolutions: 1}
