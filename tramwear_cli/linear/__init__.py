"""The model linearised at its settled curving state (issue: in-curve modes, wear frequency
response, frequency-domain ETC).

- ``evaluate``: one evaluation of the full nonlinear model (accelerations, patch records);
- ``jacobian``: Jacobians of the accelerations and patch outputs w.r.t. q, v and the OOR;
- ``response``: the steady harmonic response to the OOR of one wheel and its wear, E(f);
- ``modes``: modes of the linearised system with descriptive labels;
- ``stability``: growth rates of the linearised system and the explicit integrator's step limit;
- ``transient``: the time-domain transient a unit needs near lightly damped modes;
- ``frf``, ``curves``, ``trajectory``: frequency responses, stored E(f) curves, outputs along the motion.
The unit rows of ``solver.method: linear`` are made one layer up (``units.linear``).
See docs/linear.md.
"""
