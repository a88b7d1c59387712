"""Every parameter of a pfdem run, defined once, with its SI default, unit and meaning.

A run is described by one YAML document with the sections below; ``case`` names the case and
``case_params`` holds the parameters the case itself defines (each case declares a frozen
dataclass built with :func:`param`, exactly like the sections here).

=================  ==============================================================
section            what it holds
=================  ==============================================================
``material``       elastic and mass properties of the grains (Y, ν, ρ)
``dem``            contact laws, time step, equilibrium criteria
``phasefield``     Allen–Cahn / solute parameters and time stepping
``run``            seed, iteration cap, recording and checkpoint cadence
``case_params``    the case's own parameters (sample, loading, stop criterion)
=================  ==============================================================

A section may hold a nested section (a field whose type is a parameter dataclass, made with
:func:`section`): every oedometer case has ``case_params.sample``
(:class:`SampleParams`), written as a nested mapping and named ``case_params.sample.grains``
in ``--set`` and in error messages.

Bad input raises :class:`ConfigError` whose message is one line naming the key and what is
allowed; the command line prints it without a traceback.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
import types
import typing
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, get_args, get_origin

import yaml


class ConfigError(ValueError):
    """A configuration value or key is not acceptable; the message is one line (control
    characters a crafted key or value brings are shown escaped)."""

    def __init__(self, message: str):
        super().__init__("".join(c if c.isprintable() else repr(c)[1:-1] for c in str(message)))


def param(default: Any, unit: str, doc: str, *, gt=None, ge=None, lt=None, le=None):
    """A dataclass field carrying its unit, its one-line meaning and its allowed range.

    ``gt``/``ge``/``lt``/``le`` bound the value (strict or inclusive); tuples are bounded
    element-wise.
    """
    meta = {"unit": unit, "doc": doc, "gt": gt, "ge": ge, "lt": lt, "le": le}
    if isinstance(default, list | dict):
        raise TypeError("mutable defaults are not allowed; use a tuple")
    return field(default=default, metadata=meta)


def section(default: Any, doc: str):
    """A dataclass field holding a nested section: the frozen parameter dataclass ``default``
    (its own defaults, or a case's), documented by ``doc``."""
    if not dataclasses.is_dataclass(default):
        raise TypeError("a section's default is an instance of a parameter dataclass")
    return field(default=default, metadata={"unit": "-", "doc": doc})


# --------------------------------------------------------------------------------------------
# Sections
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class MaterialParams:
    """Elastic and mass properties shared by all grains (paper Table 1)."""

    young_modulus: float = param(70e9, "Pa", "Young's modulus Y of the grains", gt=0.0)
    poisson_ratio: float = param(0.3, "1", "Poisson's ratio ν of the grains", gt=-1.0, lt=0.5)
    density: float = param(2500.0, "kg/m3", "density ρ of the grain material", gt=0.0)


@dataclass(frozen=True, slots=True)
class DEMParams:
    """Contact laws, time step and equilibrium criteria of the discrete element stage."""

    friction_grain_grain: float = param(0.5, "1", "Coulomb friction μ between grains", ge=0.0)
    friction_grain_wall: float = param(
        0.0, "1", "Coulomb friction μ between grains and walls", ge=0.0
    )
    restitution: float = param(
        0.2, "1", "normal restitution coefficient e of a binary collision", gt=0.0, le=1.0
    )
    dt_fraction: float = param(
        0.125,
        "1",
        "time step as a fraction of the Rayleigh critical time step (at most 0.2, where the "
        "relaxations still converge: docs/measurements.md)",
        gt=0.0,
        le=0.2,
    )
    max_steps: int = param(
        2_000_000, "1", "absolute step cap of one relaxation stage (ends it, not converged)", ge=1
    )
    max_crossings: float = param(
        400.0,
        "1",
        "step cap of one relaxation in wave-crossing times of the oedometer box (ends it, "
        "flagged not converged; boxes with a force-controlled top wall)",
        gt=0.0,
    )
    kinetic_tolerance: float = param(
        1e-4,
        "1",
        "equilibrium: kinetic energy below this fraction of the elastic energy in the contacts, "
        "at every step of the window",
        gt=0.0,
    )
    unbalanced_tolerance: float = param(
        1e-2,
        "1",
        "equilibrium: mean net force on a grain below this fraction of the mean contact force, "
        "at every step of the window",
        gt=0.0,
    )
    force_tolerance: float = param(
        0.05,
        "1",
        "equilibrium: relative tolerance on the top-wall force, at every step of the window",
        gt=0.0,
        lt=1.0,
    )
    window_crossings: float = param(
        1.0,
        "1",
        "equilibrium window in wave-crossing times of the oedometer box (the time a "
        "compression wave at the target stress takes to cross its larger side)",
        gt=0.0,
    )
    stability_window: int = param(
        150, "1", "equilibrium: shortest window, steps (the window of other set-ups)", ge=1
    )
    k0_tolerance: float = param(
        0.05, "1", "equilibrium: allowed range of k0 over the window", gt=0.0
    )
    wall_tolerance: float = param(
        1.5e-3,
        "1",
        "equilibrium: allowed range of the top-wall position over the window / mean radius",
        gt=0.0,
    )
    on_not_converged: Literal["warn", "fail"] = param(
        "warn",
        "-",
        "a relaxation that reaches its step cap: warn and go on (the record says converged = "
        "0), or fail the run with an error",
    )
    skin: float = param(0.1, "1", "Verlet skin as a fraction of the mean radius", gt=0.0)
    contact_smoothing: float = param(
        5e-4,
        "1",
        "smoothing length of polygon contacts / R*: the deepest vertex and the winning "
        "plane are C¹ blends within it, so torques do not jump (0: the plain common plane)",
        ge=0.0,
    )
    overlap_smoothing: float = param(
        0.25,
        "1",
        "smoothing length of polygon contacts / their overlap for a square, scaled by "
        "(L/ρ)²/6 for other outlines (longest face L, radius of gyration ρ), where larger than "
        "the above: keeps a face pressed flat from rocking at the integrator's stability limit",
        ge=0.0,
    )
    servo_step: float = param(
        1e-4,
        "1",
        "largest move of a force-controlled wall in one step / mean radius",
        gt=0.0,
    )
    loading_servo_step: float = param(
        1e-3,
        "1",
        "the same while the sample is built: the top wall compacts the loose packing at up to "
        "this speed (the limit binds only far from the target force)",
        gt=0.0,
    )
    overlap_limit: float = param(
        0.2,
        "1",
        "an initial overlap above this fraction of the smaller radius, between grains not "
        "yet in contact, is an input error",
        gt=0.0,
    )
    rotation: Literal["free", "blocked"] = param(
        "free",
        "-",
        "free: grains turn under the contact torques; blocked: ω ≡ 0 and torques are ignored "
        "(the original code's DEM-only REV and time-step studies; a proxy for angularity)",
    )
    gravity: tuple[float, float] = param(
        (0.0, 0.0), "m/s2", "body acceleration (x, y) acting on every grain"
    )


Preparation = Literal["frictionless", "frictional"]
PAPER_RADII = (420e-6, 385e-6, 315e-6, 280e-6)  # m, the paper's undissolvable disks
PAPER_FRACTIONS = (1 / 6, 1 / 3, 1 / 3, 1 / 6)  # number fractions of its four classes
DISK_RADII = (360e-6, 330e-6, 270e-6, 240e-6)  # m, the paper's dissolvable disks
# m, the paper's dissolvable squares. Table 1 prints 500, 460, 380, 440 µm: the 440 is out of
# the table's decreasing order and gives a mean side of 437 µm and 79 squares at 15 % of 300
# grains, where the paper quotes 83 squares and the original code a mean side of 420 µm; 340 µm
# gives both (mean 420 µm, 84 squares), so the 440 is read as a typo for 340.
SQUARE_SIDES = (500e-6, 460e-6, 380e-6, 340e-6)


@dataclass(frozen=True, slots=True)
class SampleParams:
    """The oedometer sample (paper §3.1, Table 1): grains, size classes, box, load, loadings
    (:func:`pfdem.dem.sample.generate`)."""

    grains: int = param(300, "1", "number of grains", ge=2)
    radii: tuple[float, ...] = param(
        PAPER_RADII, "m", "radius classes of the undissolvable disks", gt=0.0
    )
    fractions: tuple[float, ...] = param(
        PAPER_FRACTIONS, "1", "number fraction of each undissolvable class", ge=0.0
    )
    dissolvable_fraction: float = param(
        0.0,
        "1",
        "dissolvable surface / total surface, a population of its own (paper: 0.05 or 0.15)",
        ge=0.0,
        lt=1.0,
    )
    dissolvable_shape: Literal["disk", "square"] = param(
        "disk", "-", "shape of the dissolvable grains"
    )
    undissolvable_shape: Literal["polygon", "disk"] = param(
        "polygon",
        "-",
        "the undissolvable grains after the first loading: inscribed polygons of the case's "
        "vertices (the paper's) or exact disks (closed-form contacts and mass; the polygon kept "
        "for output)",
    )
    disk_radii: tuple[float, ...] = param(
        DISK_RADII, "m", "radius classes of dissolvable disks", gt=0.0
    )
    square_sides: tuple[float, ...] = param(
        SQUARE_SIDES, "m", "side classes of dissolvable squares", gt=0.0
    )
    dissolvable_fractions: tuple[float, ...] = param(
        PAPER_FRACTIONS, "1", "number fraction of each dissolvable class", ge=0.0
    )
    box_factor: float = param(
        0.6, "1", "box width W = 2·L̄·√(N/box_factor), L̄ the number mean of R and L/2", gt=0.0
    )
    loose_factor: float = param(
        1.8, "1", "height of the loose packing = N·loose_factor·(2L̄)²/W", gt=0.0
    )
    line_force_factor: float = param(0.002, "1", "top line force / (Y·R̄_u) (paper: 4/2000)", gt=0.0)
    loading_steps: int = param(500_000, "1", "step cap of each loading of the sample", ge=1)
    preparation: Preparation = param(
        "frictionless",
        "-",
        "loadings of the sample without friction (the paper's) or with the run's friction",
    )
    file: str = param(
        "",
        "-",
        "CSV of given grains instead of drawn ones (x, y, radius, kind per disk, or grain, x, y, "
        "kind per outline vertex; pfdem.io.samples): the box is their extent, the size classes "
        "and dissolvable population above are then not used; a relative path is read from the "
        "config file's folder and stored absolute; empty: draw the sample",
    )

    @property
    def dissolvable_sizes(self) -> tuple[float, ...]:
        """The radii (disks) or sides (squares) of the dissolvable classes, m."""
        return self.square_sides if self.dissolvable_shape == "square" else self.disk_radii


@dataclass(frozen=True, slots=True)
class PhaseFieldParams:
    """Allen–Cahn and solute parameters (paper §2.2, Tables 1–3), in consistent SI units.

    The paper's phase-field values are dimensionless numbers on a mesh in micrometres. They map
    to SI by one scaling: lengths in metres, so κ_SI = κ_paper·(1e-6 m)² and
    κ_c,SI = κ_c,paper·(1e-6 m)²; the energy densities (h, e, E_mec, χ), the mobility L and the
    pseudo-time (s) keep their numbers. Interface widths, front speeds (µm/s → 1e-6 m/s) and the
    curvature term L·κ/R then scale consistently. Defaults: the acid oedometer (κ = 3 on µm,
    L = 1, h ≈ the original code's 0.0062/16, so w_slope ≈ 61 µm); Table 2 for χ and κ_c.
    """

    mobility: float = param(1.0, "1/(Pa s)", "Allen–Cahn mobility L", gt=0.0)
    gradient_coefficient: float = param(
        3e-12, "J/m", "gradient energy coefficient κ of every η", gt=0.0
    )
    barrier_height: float = param(
        4e-4, "J/m3", "double-well height h of f_loc = 16h·Σ η²(1−η)²", gt=0.0
    )
    mode: Literal["acid", "pressure_solution"] = param(
        "acid",
        "-",
        "acid: η only, solute evacuated; pressure_solution: η and solute c with E_che = χ·c",
    )
    chemical_coefficient: float = param(
        0.5, "J/m3", "χ of the chemical energy E_che = χ·c·η²(3−2η) (pressure solution)", ge=0.0
    )
    solute_diffusivity: float = param(
        5e-11, "m2/s", "solute diffusion coefficient κ_c in pores and contacts", ge=0.0
    )
    nodes_per_width: float = param(
        8.0, "1", "mesh nodes per interface width w_slope = √(κ/2h) (front speed to 1 %)", gt=0.0
    )
    dt: float | None = param(
        None,
        "s",
        "phase-field time step (levels: the level-0 step), capped at the reaction stability "
        "limit 5/r; null: the automatic accurate step",
        gt=0.0,
    )
    dt_factor: float = param(
        0.2,
        "1",
        "automatic step × the fastest local rate L·(32h + 6·max|E| + 1.5·P·χ)",
        gt=0.0,
        le=1.0,
    )
    dt_control: Literal["fixed", "levels", "change"] = param(
        "fixed",
        "-",
        "fixed step; levels: dt₀/2^k by the mean |E_d| on contact nodes (paper §4); "
        "change: limit max |Δη| per step",
    )
    level_thresholds: tuple[float, float, float] = param(
        (0.025, 0.05, 0.075),
        "J/m3",
        "levels: mean |E_d| on contact nodes at which dt₀ is halved, quartered, divided by 8",
        ge=0.0,
    )
    max_change: float = param(
        0.05, "1", "change: largest |Δη| allowed at any node in one accepted step", gt=0.0, le=1.0
    )


@dataclass(frozen=True, slots=True)
class RunParams:
    """Reproducibility, stopping and recording."""

    seed: int = param(
        0,
        "1",
        "seed of every random draw of the run (stored as a 64-bit integer)",
        ge=0,
        le=2**63 - 1,
    )
    max_iterations: int = param(100, "1", "cap on the number of iterations", ge=1)
    snapshot_every: int = param(
        1, "1", "record grain outlines and contacts every this many iterations", ge=1
    )
    fields_every: int = param(
        1,
        "1",
        "store the phase-field pictures (eta, solute) with the snapshots of every this many "
        "iterations (a multiple of snapshot_every: the others store none)",
        ge=1,
    )
    checkpoint_every: int = param(1, "1", "write a checkpoint every this many iterations", ge=1)


@dataclass(frozen=True, slots=True)
class Config:
    """A whole run: the case name, the shared sections and the case's own parameters."""

    case: str
    case_params: Any
    material: MaterialParams = MaterialParams()
    dem: DEMParams = DEMParams()
    phasefield: PhaseFieldParams = PhaseFieldParams()
    run: RunParams = RunParams()


SECTIONS: dict[str, type] = {
    "material": MaterialParams,
    "dem": DEMParams,
    "phasefield": PhaseFieldParams,
    "run": RunParams,
}


# --------------------------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------------------------


def _same_word(a: str, b: str) -> bool:
    """Two word parts of keys that are one word: equal, one the start of the other (at least
    three letters: ``fric``, ``youngs``), or one typo apart in a word of five letters or more."""
    short, longer = sorted((a, b), key=len)
    if a == b or (len(short) >= 3 and longer.startswith(short)):
        return True
    return len(short) >= 5 and difflib.SequenceMatcher(None, a, b).ratio() >= 0.9


def _by_words(key: str, names: list[str], shown: int = 3) -> list[str]:
    """The names (first ``shown``, in their order) that share the largest part of their word
    parts (split on ``_``) with ``key``, counted both ways."""
    words = key.lower().split("_")
    scores = {}
    for name in names:
        parts = name.rpartition(".")[2].split("_")
        shared = sum(any(_same_word(w, p) for p in parts) for w in words) / len(words)
        shared += sum(any(_same_word(p, w) for w in words) for p in parts) / len(parts)
        if shared:
            scores[name] = shared
    return [n for n in scores if scores[n] == max(scores.values())][:shown]


def _suggest(key: str, allowed: list[str], elsewhere: Sequence[str] = ()) -> str:
    """``(did you mean ...?); allowed: ...`` for an unknown ``key``: the allowed names that share
    its word parts, else the names of other sections (``section.key``) that do, else the
    allowed name closest in spelling."""
    close = (
        _by_words(key, allowed)
        or _by_words(key, list(elsewhere))
        or difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
    )
    quoted = [f"'{name}'" for name in close]
    either = " or ".join([", ".join(quoted[:-1]), quoted[-1]] if len(quoted) > 1 else quoted)
    hint = f" (did you mean {either}?)" if close else ""
    return f"{hint}; allowed: {', '.join(allowed)}"


def _qualified(sections: Mapping[str, type]) -> list[str]:
    """``section.key`` (``section.nested.key`` in nested sections) for every field of the given
    section classes."""
    names = []
    for name, cls in sections.items():
        hints = typing.get_type_hints(cls)
        for f in dataclasses.fields(cls):
            nested = hints[f.name]
            if dataclasses.is_dataclass(nested):
                names += _qualified({f"{name}.{f.name}": nested})
            else:
                names.append(f"{name}.{f.name}")
    return names


def _coerce_scalar(value: Any, kind: type, where: str) -> Any:
    if kind is bool:
        if isinstance(value, bool):
            return value
        raise ConfigError(f"{where}: expected true or false, got {value!r}")
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{where}: expected an integer, got {value!r}")
        if isinstance(value, float) and not value.is_integer():
            raise ConfigError(f"{where}: expected an integer, got {value!r}")
        return int(value)
    if kind is float:
        if isinstance(value, str):  # YAML 1.1 reads 70e9 (no dot) as a string
            try:
                value = float(value)
            except ValueError:
                raise ConfigError(f"{where}: expected a number, got {value!r}") from None
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{where}: expected a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise ConfigError(f"{where}: expected a finite number, got {value!r}")
        return value
    if kind is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}: expected a string, got {value!r}")
        return value
    raise TypeError(f"unsupported parameter type {kind!r} at {where}")


def _coerce(value: Any, hint: Any, where: str) -> Any:
    origin = get_origin(hint)
    if origin is Literal:
        choices = get_args(hint)
        if value not in choices:
            raise ConfigError(
                f"{where}: {value!r} is not allowed; choose one of {', '.join(map(str, choices))}"
            )
        return value
    if origin is tuple:
        args = get_args(hint)
        if not isinstance(value, list | tuple):
            raise ConfigError(f"{where}: expected a list, got {value!r}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_coerce(v, args[0], f"{where}[{k}]") for k, v in enumerate(value))
        if len(value) != len(args):
            raise ConfigError(f"{where}: expected a list of {len(args)} values, got {len(value)}")
        return tuple(
            _coerce(v, a, f"{where}[{k}]") for k, (v, a) in enumerate(zip(value, args, strict=True))
        )
    if origin in (typing.Union, types.UnionType):
        args = [a for a in get_args(hint) if a is not type(None)]
        if value is None:
            return None
        return _coerce(value, args[0], where)
    return _coerce_scalar(value, hint, where)


def _check_range(value: Any, meta: Mapping[str, Any], where: str) -> None:
    if isinstance(value, tuple):
        for k, v in enumerate(value):
            _check_range(v, meta, f"{where}[{k}]")
        return
    if not isinstance(value, int | float) or isinstance(value, bool):
        return
    bounds = [(op, meta.get(op)) for op in _CHECKS if meta.get(op) is not None]
    if not all(_CHECKS[op][1](value, bound) for op, bound in bounds):
        allowed = " and ".join(f"value {_CHECKS[op][0]} {bound}" for op, bound in bounds)
        raise ConfigError(f"{where} = {value!r} is out of range; allowed: {allowed}")


_CHECKS = {
    "gt": (">", lambda v, b: v > b),
    "ge": (">=", lambda v, b: v >= b),
    "lt": ("<", lambda v, b: v < b),
    "le": ("<=", lambda v, b: v <= b),
}


def parse_section(
    cls: type, data: Any, where: str, elsewhere: Mapping[str, type] | None = None
) -> Any:
    """Build the frozen dataclass ``cls`` from a mapping, validating keys, types and ranges;
    an unknown key may be suggested from the sections ``elsewhere`` (name to class)."""
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise ConfigError(f"{where}: expected a mapping of keys to values, got {data!r}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in data:
        if key not in fields:
            raise ConfigError(_unknown(cls, where, str(key), hints, elsewhere or {}))
    values = {}
    for name, f in fields.items():
        if name not in data:
            continue
        if dataclasses.is_dataclass(hints[name]):
            values[name] = _parse_nested(f.default, data[name], f"{where}.{name}")
            continue
        value = _coerce(data[name], hints[name], f"{where}.{name}")
        _check_range(value, f.metadata, f"{where}.{name}")
        values[name] = value
    return cls(**values)


def _parse_nested(default: Any, data: Any, where: str) -> Any:
    """A nested section: the keys given replace those of its ``default`` instance."""
    given = parse_section(type(default), data, where)
    keys = set(data or {})
    return dataclasses.replace(default, **{k: getattr(given, k) for k in keys})


def _unknown(
    cls: type, where: str, key: str, hints: Mapping[str, Any], elsewhere: Mapping[str, type]
) -> str:
    """The message of an unknown key: a key of a nested section is named where it lives,
    others get the suggestions of :func:`_suggest` (this section's keys, then ``elsewhere``'s)."""
    for name, hint in hints.items():
        if dataclasses.is_dataclass(hint) and key in {f.name for f in dataclasses.fields(hint)}:
            return f"unknown key '{where}.{key}' (did you mean '{where}.{name}.{key}'?)"
    hint = _suggest(key, [f.name for f in dataclasses.fields(cls)], _qualified(elsewhere))
    return f"unknown key '{where}.{key}'{hint}"


def from_mapping(data: Any, case_params_type: Callable[[str], type]) -> Config:
    """Validate a whole config mapping; ``case_params_type(name)`` gives the case's dataclass."""
    if not isinstance(data, Mapping):
        raise ConfigError("the config must be a mapping with at least the key 'case'")
    allowed = ["case", "case_params", *SECTIONS]
    for key in data:
        if key not in allowed:
            hint = _suggest(str(key), allowed, _qualified(SECTIONS))
            raise ConfigError(f"unknown key '{key}'{hint}")
    if "case" not in data:
        raise ConfigError("missing key 'case': name the case to run (see 'pfdem defaults --help')")
    case = data["case"]
    params_type = case_params_type(case)
    every = {**SECTIONS, "case_params": params_type}
    others = {name: {n: c for n, c in every.items() if n != name} for name in SECTIONS}
    sections = {
        name: parse_section(cls, data.get(name), name, others[name])
        for name, cls in SECTIONS.items()
    }
    case_params = parse_section(params_type, data.get("case_params"), "case_params", SECTIONS)
    return Config(case=case, case_params=case_params, **sections)


MAX_DEPTH = 20
"""Deepest nesting of lists and mappings a config may hold (a config needs four)."""
MAX_ALIASES = 20
"""Most alias references (``*name``) a config may hold. Bounds what an alias chain expands
to (at most about 3^(20/3) ≈ 1 500 copies) so that no "billion laughs" value reaches
validation or an error message."""


class _StrictLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that refuses what would silently change a config: a key given
    twice, integers YAML 1.1 reads in another base (``010`` is 8, ``0x10`` is 16) or as
    sexagesimal (``1:30`` is 90), the 1.1 booleans other than true/false (``yes``, ``off``),
    and documents deeper than :data:`MAX_DEPTH` or with more than :data:`MAX_ALIASES`
    aliases."""

    def __init__(self, stream):
        super().__init__(stream)
        self._depth, self._aliases = 0, 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise yaml.composer.ComposerError(
                    None, None, f"more than {MAX_ALIASES} aliases", self.peek_event().start_mark
                )
        self._depth += 1
        if self._depth > MAX_DEPTH:
            raise yaml.composer.ComposerError(
                None, None, f"nested deeper than {MAX_DEPTH} levels", self.peek_event().start_mark
            )
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None,
                    None,
                    f"duplicate key {key!r} (first given at line {seen[key] + 1})",
                    key_node.start_mark,
                )
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep)

    def construct_yaml_int(self, node):
        text = str(node.value).replace("_", "")
        if not _DECIMAL.fullmatch(text) or "_" in str(node.value):
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"{node.value!r} is an integer in another notation in YAML 1.1; "
                "write it in plain decimal, or quote it for a string",
                node.start_mark,
            )
        return super().construct_yaml_int(node)

    def construct_yaml_bool(self, node):
        if str(node.value).lower() not in ("true", "false"):
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"{node.value!r} is a boolean in YAML 1.1; write true or false, or "
                "quote it for a string",
                node.start_mark,
            )
        return super().construct_yaml_bool(node)


_DECIMAL = re.compile(r"[-+]?(0|[1-9][0-9]*)")
_StrictLoader.add_constructor("tag:yaml.org,2002:int", _StrictLoader.construct_yaml_int)
_StrictLoader.add_constructor("tag:yaml.org,2002:bool", _StrictLoader.construct_yaml_bool)


def safe_load(text: str, what: str = "the config") -> Any:
    """YAML text to Python data with :class:`_StrictLoader`; a one-line ConfigError naming
    the line and column otherwise."""
    try:
        return yaml.load(text, Loader=_StrictLoader)  # noqa: S506 (a SafeLoader)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise ConfigError(f"{what} is not valid YAML{at}: {getattr(err, 'problem', err)}") from None


def loads(text: str, case_params_type: Callable[[str], type]) -> Config:
    """Parse YAML text (:func:`safe_load`, strict) into a validated :class:`Config`."""
    return from_mapping(safe_load(text), case_params_type)


def with_sample_file_from(config: Config, folder: str | Path) -> Config:
    """``config`` with a relative ``case_params.sample.file`` (``~`` expanded) made an
    absolute path from ``folder``, the config file's: the config runs from any directory, and
    the copy stored in the run file names the file that was read."""
    sample = getattr(config.case_params, "sample", None)
    if not isinstance(sample, SampleParams) or not sample.file:
        return config
    file = Path(sample.file).expanduser()
    file = str(file if file.is_absolute() else (Path(folder) / file).resolve())
    if file == sample.file:
        return config
    sample = dataclasses.replace(sample, file=file)
    return dataclasses.replace(
        config, case_params=dataclasses.replace(config.case_params, sample=sample)
    )


# --------------------------------------------------------------------------------------------
# Dumping
# --------------------------------------------------------------------------------------------


def _float_text(x: float) -> str:
    """Floats that YAML 1.1 reads back as floats: 7.0e+10 rather than 7e+10 or 70000000000.0."""
    if x == 0 or 1e-3 <= abs(x) < 1e5:
        return repr(x)
    mantissa, exponent = f"{x:.15e}".split("e")
    mantissa = mantissa.rstrip("0")
    mantissa += "0" if mantissa.endswith(".") else ""
    return f"{mantissa}e{exponent[0]}{int(exponent[1:]):02d}"


def _yaml_value(value: Any) -> str:
    if isinstance(value, float):
        return _float_text(value)
    if isinstance(value, tuple):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    text = yaml.safe_dump(value, default_flow_style=True, width=1000).strip()
    return text.removesuffix("\n...").removesuffix("...").strip()


def _dump_section(obj: Any, commented: bool, indent: str = "  ") -> list[str]:
    hints = typing.get_type_hints(type(obj))
    lines = []
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value):
            if commented:
                lines.append(f"{indent}# {f.metadata['doc']}")
            lines.append(f"{indent}{f.name}:")
            lines += _dump_section(value, commented, indent + "  ")
            continue
        if commented:
            choices = get_args(hints[f.name]) if get_origin(hints[f.name]) is Literal else ()
            extra = f"; one of {', '.join(map(str, choices))}" if choices else ""
            lines.append(f"{indent}# {f.metadata['doc']} [{f.metadata['unit']}]{extra}")
        lines.append(f"{indent}{f.name}: {_yaml_value(value)}")
    return lines


def dumps(config: Config, commented: bool = True) -> str:
    """The complete YAML of a config; with comments it is the documentation of every key."""
    lines = []
    if commented:
        lines += [
            "# pfdem run configuration: SI units throughout; every key is optional but 'case'."
        ]
    lines += [f"case: {config.case}", ""]
    parts = [("case_params", config.case_params)] + [(n, getattr(config, n)) for n in SECTIONS]
    for name, obj in parts:
        if commented:
            lines.append(f"# {(type(obj).__doc__ or '').strip().splitlines()[0]}")
        lines.append(f"{name}:")
        lines += _dump_section(obj, commented)
        lines.append("")
    return "\n".join(lines)


def parameters(config: Config) -> dict[str, tuple[Any, str, str]]:
    """Every parameter of ``config`` as ``{"section_key": (value, unit, doc)}``, in the
    order of :func:`dumps` (``case_params`` first, nested sections in place); the names are
    valid netCDF/CF attribute names (``case_params.sample.grains`` →
    ``case_params_sample_grains``)."""
    parts = [("case_params", config.case_params)] + [(n, getattr(config, n)) for n in SECTIONS]
    out: dict[str, tuple[Any, str, str]] = {}

    def add(prefix: str, obj: Any) -> None:
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            if dataclasses.is_dataclass(value):
                add(f"{prefix}_{f.name}", value)
            else:
                out[f"{prefix}_{f.name}"] = (value, f.metadata["unit"], f.metadata["doc"])

    for section, obj in parts:
        add(section, obj)
    return out
