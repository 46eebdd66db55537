"""The per-case layer: a case's settled state and its work units, for both methods
(``solver.method: time`` integrates, ``linear`` evaluates the linearisation). Above the
simulation (``simulation``) and the linearised model (``linear``), below the study that
runs it and the closed loop (``evolve``).

- ``state``: ``SettledState`` and its file;
- ``settle``: settling a case (steady curving state, stability check, baseline), ``SimulationFailure``;
- ``recipes``: the runs of a unit (transient, recording window, OOR) and their transients;
- ``rows``: the rows of a unit, the contract of the result files (``study.columns``);
- ``linear``: the linearisation kept in the settled state and the rows of ``solver.method: linear``;
- ``work``: the work functions the study runs (``study.protocol.WorkFunctions``) and the worker warm-up;
- ``inspect``: readable views of a settled state (``tramwear contact``).
"""
