"""Fuzzed configs: any mutation of a valid config loads or fails with a one-line ConfigError,
never another exception (hypothesis)."""

from __future__ import annotations

import math

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pfdem import config as cfg
from pfdem import resolution

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
)
values = st.recursive(
    scalars,
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner, max_size=3)
    ),
    max_leaves=8,
)


OUTCOMES = {"valid": 0, "error": 0}


def _defaults(case: str) -> dict:
    return cfg.safe_load(cfg.dumps(resolution.resolve(case), commented=False))


@pytest.mark.parametrize(
    "case",
    [
        "disk_dissolution",
        "oedometer_acid",
        "pressure_solution_two_grains",
        "pressure_solution_multigrain",
        "discretisation",
    ],
)
@settings(
    max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(data=st.data())
def test_mutated_config_loads_or_fails_in_one_line(case, data):
    """Replace, delete or add one to three keys with arbitrary YAML values (numbers out of
    range, NaN, huge integers, strings, lists, mappings, null)."""
    config = _defaults(case)
    for _ in range(data.draw(st.integers(1, 3))):
        section = data.draw(st.sampled_from(sorted(config)))
        action = data.draw(st.sampled_from(["replace", "delete", "add"]))
        if not isinstance(config[section], dict) or action == "replace" and section == "case":
            config[section] = data.draw(values)
            continue
        keys = sorted(config[section])
        if action == "add" or not keys:
            config[section][data.draw(st.text(min_size=1, max_size=8))] = data.draw(values)
        elif action == "delete":
            del config[section][data.draw(st.sampled_from(keys))]
        else:
            config[section][data.draw(st.sampled_from(keys))] = data.draw(values)
    text = yaml.safe_dump(config, allow_unicode=True)
    try:
        loaded = resolution.load_config(text)
    except cfg.ConfigError as err:
        assert "\n" not in str(err)
        OUTCOMES["error"] += 1
        return
    OUTCOMES["valid"] += 1
    for section in (loaded.dem, loaded.material, loaded.phasefield, loaded.run):
        for name in section.__dataclass_fields__:
            value = getattr(section, name)
            if isinstance(value, float):
                assert math.isfinite(value), name
