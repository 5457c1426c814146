"""The lumped-parameter network assembler that builds every ridelab model."""

from .network import Assembly, Element, Network, combine_rows

__all__ = ["Assembly", "Element", "Network", "combine_rows"]
