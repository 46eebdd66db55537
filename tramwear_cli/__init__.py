"""tramwear: which out-of-round orders of tram wheels grow into polygonal wheels.

Layers, each importing only from those below it (docs/architecture.md; checked by
``lint-imports``): ``commands``; ``report`` and ``evolve`` (closed loop); ``study`` (batch
runner, result store, ETC table); ``units`` (a case's settled state and work units);
``linear`` (the linearised model); ``simulation`` (time-domain kernel); ``scenario``;
``track``; ``vehicle`` and ``excitation``; ``etc`` (evolution tendency curves); ``contact``
and ``wear``; ``profiles``; and the ground floor (``curve``, ``wheels``, ``materials``,
``choices``, ``textfile``).
"""

__version__ = "0.1.0"
