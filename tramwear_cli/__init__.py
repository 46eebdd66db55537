"""tramwear: which out-of-round orders of tram wheels grow into polygonal wheels.

Layers (each usable on its own): ``profiles`` and ``contact`` (wheel–rail contact),
``wear`` (KTH wear model), ``vehicle`` and ``track`` (the generic low-floor tram module),
``simulation`` (time-domain kernel and work units), ``scenario`` and ``study`` (batch
runner and result store), ``etc`` (evolution tendency curves and plots).
"""

__version__ = "0.1.0"
