"""Normal damping of the wheel–rail contact: the dashpot beside the Hertz spring of every
patch, used by the simulation (``simulation.setup``) and the vehicle-on-track modes
(``vehicle.modes``)."""

NORMAL_CONTACT_DAMPING_NSPM = 1.0e5
"""Normal damping c_n of every wheel–rail contact patch (N·s/m): N = max(0, N_Hertz(δ) + c_n δ̇).

Why a term at all: elastic wheel–rail contact elements in multibody codes carry a normal
damper beside the Hertz spring (e.g. the Hertz contact with hysteresis damping of Lankarani &
Nikravesh 1990, *J. Mech. Des.* 112:369–376, in the wheel–rail model of Pombo & Ambrósio 2005,
*Int. J. Veh. Syst. Model. Test.* 1:79–105); without one the unsprung mass rides undamped on a
1 GN/m spring. On a rigid track it also stands for the damping that the rail support adds in
series: vehicle–track models give each rail fastening 5·10⁴ N·s/m vertically (e.g.
"Formulation of a linearized model for vehicle–track interactions", Shock and Vibration 2019,
2015465, Table 2), and a wheel load spreads over several fastenings. The value is an
assumption, not a measurement.

Why this value: it damps the unsprung mass of a rigid wheel (wheel 210 kg + half the axle
bridge ≈ 435 kg) on the linearised Hertz spring at the static load (1.05 GN/m) with
ζ = c_n / (2 √(k m)) ≈ 0.07, and the rims of resilient wheels (90 kg) with ζ ≈ 0.16: light
damping, far from critical, of the order that the rubber gives the modes below 150 Hz.
Within the ETC band the dashpot adds at most c_n ω / k_n ≈ 0.09 (150 Hz) to the Hertz force's
response to a radius deviation; docs/simulation.md has its measured effect on E.
"""
