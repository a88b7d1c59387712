"""A case's config from its defaults, profile and changes, or from a config file's text.

The layers, last wins: the shared defaults (:mod:`pfdem.config`), the case's own ``DEFAULTS``,
its named profile (``quick``, ``paper``), ``changes`` as ``{"section.key": value}``, then
``SECTION.KEY=VALUE`` assignments with their values read as YAML (``pfdem defaults --set``).
"""

from __future__ import annotations

from pfdem import cases
from pfdem import config as cfg


def load_config(text: str) -> cfg.Config:
    """Validate a config text against the shared sections and its case's parameters."""
    return cfg.loads(text, cases.params_type)


def _assign(data: dict, path: list[str], value) -> None:
    """Set ``value`` at the dotted ``path`` (section, [nested section,] key) of a mapping."""
    node = data
    for part in path[:-1]:
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            raise cfg.ConfigError(f"{'.'.join(path)}: '{part}' is a value, not a section")
    node[path[-1]] = value


def _override(data: dict, assignment: str) -> None:
    """Apply ``section.key=value`` or ``section.nested.key=value`` (value read as YAML) to a
    nested config mapping."""
    key, sep, text = assignment.partition("=")
    path = key.strip().split(".")
    if not sep or len(path) < 2 or not all(path):
        raise cfg.ConfigError(f"--set takes SECTION.KEY=VALUE, got {assignment!r}")
    _assign(data, path, cfg.safe_load(text, f"--set {key}: {text!r}"))


def _apply(data: dict, overrides: dict) -> None:
    for key, value in overrides.items():
        _assign(data, key.split("."), value)


def resolve(case_name: str, profile: str | None = None, assignments=(), changes=None) -> cfg.Config:
    """A case's config: the shared defaults, the case's own ``DEFAULTS`` (e.g. its phase-field
    parameters), then its named profile, then ``changes`` (``{"section.key": value}``), then
    ``SECTION.KEY=VALUE`` assignments (values read as YAML)."""
    case = cases.get(case_name)
    data: dict = {"case": case_name}
    _apply(data, getattr(case, "DEFAULTS", {}))
    if profile is not None:
        profiles = getattr(case, "PROFILES", {})
        if profile not in profiles:
            raise cfg.ConfigError(
                f"case {case_name} has no profile {profile!r}; available: "
                f"{', '.join(sorted(profiles)) or 'none'}"
            )
        _apply(data, profiles[profile])
    _apply(data, changes or {})
    for assignment in assignments:
        _override(data, assignment)
    return cfg.from_mapping(data, cases.params_type)
