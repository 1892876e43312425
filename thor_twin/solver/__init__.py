"""The numba THOR-50M solver: simulate, SolverSession, simulate_many, simulate_batch, the effect
catalog and the calibration parameters. See docs/ARCHITECTURE.md (Solver) and docs/MODEL.md."""
from .api import SimulationResult, SolverSession, simulate
from .batch import simulate_batch
from .effects import EFFECTS, EffectSpec, calibration_parameters, resolve_effects
from .model import load_model
from .parallel import simulate_many
from .params import ParamSpec

__all__ = ["simulate", "simulate_many", "simulate_batch", "SolverSession", "SimulationResult", "EFFECTS", "EffectSpec",
           "ParamSpec", "calibration_parameters", "resolve_effects", "load_model"]
