"""What the wheels run on: the operating speed in a curve (``speed``), the support of the rail
(``support``: rigid, or elastic with its constants) and the elastic track's rail masses
(``elastic``). The curve's geometry is ``tramwear_cli.curve``, below the vehicle model."""

from tramwear_cli.track.speed import DEFAULT_LATERAL_ACCELERATION_MPS2, curving_speed_mps, kmh_to_mps, mps_to_kmh

__all__ = ["DEFAULT_LATERAL_ACCELERATION_MPS2", "curving_speed_mps", "kmh_to_mps", "mps_to_kmh"]
