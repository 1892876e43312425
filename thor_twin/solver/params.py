"""Parameter specifications shared by the model file, the calibration parameters and the effect
catalog."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ParamSpec:
    """One parameter: SI unit, nominal value, accepted range [lo, hi] and where it comes from.
    ``draw``: how a random value is drawn in the range (``NAME:random``): "uniform", or
    "log-uniform" for a scale such as a frequency spanning decades (needs lo > 0)."""

    unit: str
    nominal: float
    lo: float
    hi: float
    source: str
    draw: str = "uniform"

    def __post_init__(self):
        from ..errors import ConfigError

        if self.draw not in ("uniform", "log-uniform"):
            raise ConfigError(f"parameter draw {self.draw!r}: 'uniform' or 'log-uniform'")
        if self.draw == "log-uniform" and not self.lo > 0:
            raise ConfigError(f"log-uniform draw needs a positive range, got [{self.lo:g}, {self.hi:g}]")

    def sample(self, rng) -> float:
        """One random value in the range from numpy Generator ``rng`` (one uniform draw)."""
        import math

        if self.draw == "log-uniform":
            v = math.exp(rng.uniform(math.log(self.lo), math.log(self.hi)))
            return float(min(max(v, self.lo), self.hi))
        return float(rng.uniform(self.lo, self.hi))

    def check(self, name: str, value) -> float:
        from ..errors import ConfigError

        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ConfigError(f"parameter {name} = {value!r}: not a number") from None
        if not (v == v) or not (self.lo <= v <= self.hi):
            raise ConfigError(f"parameter {name} = {value!r} {self.unit} outside its range "
                              f"[{self.lo:g}, {self.hi:g}] {self.unit}")
        return v

    def to_dict(self) -> dict:
        d = {"unit": self.unit, "nominal": self.nominal, "lo": self.lo, "hi": self.hi,
             "source": self.source}
        if self.draw != "uniform":
            d["draw"] = self.draw
        return d
