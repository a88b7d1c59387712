"""Parameters: defaults, YAML round trip, and one-line errors that name the key."""

from __future__ import annotations

import dataclasses
from typing import Literal

import pytest

from pfdem import cases
from pfdem import config as cfg
from pfdem.resolution import resolve


def load(text: str) -> cfg.Config:
    return cfg.loads(text, cases.params_type)


def test_every_parameter_has_unit_and_doc():
    """Each parameter is defined once with an SI unit and a one-line meaning."""
    for section in [*cfg.SECTIONS.values(), cfg.SampleParams]:
        for f in dataclasses.fields(section):
            assert f.metadata["unit"], f.name
            assert f.metadata["doc"] and "\n" not in f.metadata["doc"], f.name


@pytest.mark.parametrize("case", sorted(cases.BUILT_IN))
def test_defaults_round_trip_through_yaml(case):
    """`pfdem defaults` output (and every profile's) is accepted back and gives the same config."""
    for profile in [None, *getattr(cases.get(case), "PROFILES", {})]:
        config = resolve(case, profile)
        for commented in (True, False):
            assert load(cfg.dumps(config, commented=commented)) == config


@pytest.mark.parametrize("case", sorted(cases.BUILT_IN))
def test_every_case_has_the_profiles_the_help_offers(case):
    """`pfdem defaults CASE --profile quick|paper` works for every case."""
    assert {"quick", "paper"} <= set(cases.get(case).PROFILES)


def test_changed_values_round_trip():
    config = load(
        "case: disk_dissolution\nmaterial: {young_modulus: 1.5e+9, poisson_ratio: -0.2}\n"
    )
    assert config.material.young_modulus == 1.5e9
    assert load(cfg.dumps(config)) == config


def test_a_nested_section_keeps_the_case_defaults_of_the_keys_not_given():
    """The acid case's sample defaults to 15 % squares; setting its size leaves them."""
    config = load("case: oedometer_acid\ncase_params:\n  sample:\n    grains: 40\n")
    sample = config.case_params.sample
    assert (sample.grains, sample.dissolvable_fraction, sample.dissolvable_shape) == (
        40,
        0.15,
        "square",
    )
    assert resolve("oedometer_acid", None, ["case_params.sample.grains=40"]) == config
    assert resolve("pressure_solution_multigrain").case_params.sample.line_force_factor == 0.004


def test_yaml_11_exponent_without_dot_is_read_as_number():
    """YAML 1.1 reads 70e9 as a string; a user writing it still gets a float."""
    assert (
        load("case: disk_dissolution\nmaterial: {young_modulus: 70e9}\n").material.young_modulus
        == 70e9
    )


@pytest.mark.parametrize(
    "text, expected",
    [
        (
            "case: disk_dissolution\nmaterial: {youngs_modulus: 1.0}",
            "unknown key 'material.youngs_modulus' (did you mean 'young_modulus'?)",
        ),
        (
            "case: disk_dissolution\nmaterail: {}",
            "unknown key 'materail' (did you mean 'material'?)",
        ),
        (
            "case: disk_dissolution\nmaterial: {young_modulus: -7.0e+10}",
            "material.young_modulus = -70000000000.0 is out of range; allowed: value > 0.0",
        ),
        (
            "case: disk_dissolution\nmaterial: {poisson_ratio: 0.5}",
            "material.poisson_ratio = 0.5 is out of range; allowed: value > -1.0 and value < 0.5",
        ),
        ("case: disk_dissolution\nmaterial: {poisson_ratio: -1.0}", "out of range"),
        (
            "case: disk_dissolution\ndem: {restitution: 0.0}",
            "dem.restitution = 0.0 is out of range; allowed: value > 0.0 and value <= 1.0",
        ),
        ("case: disk_dissolution\ndem: {restitution: 1.2}", "dem.restitution"),
        (
            "case: disk_dissolution\ndem: {dt_fraction: 0.5}",
            "dem.dt_fraction = 0.5 is out of range; allowed: value > 0.0 and value <= 0.2",
        ),
        (
            "case: disk_dissolution\ndem: {max_steps: 10.5}",
            "dem.max_steps: expected an integer, got 10.5",
        ),
        (
            "case: disk_dissolution\nmaterial: {density: stone}",
            "material.density: expected a number, got 'stone'",
        ),
        (
            "case: disk_dissolution\nmaterial: {density: true}",
            "material.density: expected a number, got True",
        ),
        ("case: disk_dissolution\nmaterial: [1, 2]", "material: expected a mapping"),
        ("case: nope", "unknown case 'nope'; available:"),
        ("material: {}", "missing key 'case'"),
        ("case: disk_dissolution\nmaterial: {density: [1", "not valid YAML at line"),
        # strict YAML: what YAML 1.1 would silently read otherwise
        (
            "case: disk_dissolution\nrun: {seed: 1}\nrun: {seed: 2}",
            "line 3, column 1: duplicate key 'run' (first given at line 2)",
        ),
        (
            "case: disk_dissolution\ncase: oedometer_acid",
            "duplicate key 'case' (first given at line 1)",
        ),
        ("case: disk_dissolution\nrun: {seed: 010}", "'010' is an integer in another notation"),
        ("case: disk_dissolution\nrun: {seed: 0x10}", "'0x10' is an integer in another notation"),
        ("case: disk_dissolution\nrun: {seed: 1:30}", "'1:30' is an integer in another notation"),
        ("case: disk_dissolution\ncase_params: {dissolve: off}", "'off' is a boolean in YAML 1.1"),
        (
            "case: disk_dissolution\nrun: {seed: 18446744073709551616}",
            "run.seed = 18446744073709551616 is out of range; allowed: value >= 0 and value <= 9223",
        ),
        ("case: " + "[" * 2000 + "]" * 2000, "nested deeper than 20 levels"),
        # nested sections: the full dotted key, and where a key moved to
        (
            "case: oedometer_acid\ncase_params: {sample: {grains: 1}}",
            "case_params.sample.grains = 1 is out of range; allowed: value >= 2",
        ),
        (
            "case: oedometer_acid\ncase_params: {sample: {grain: 10}}",
            "unknown key 'case_params.sample.grain' (did you mean 'grains'?)",
        ),
        (
            "case: oedometer_acid\ncase_params: {grains: 60}",
            "unknown key 'case_params.grains' (did you mean 'case_params.sample.grains'?)",
        ),
        (
            "case: oedometer_acid\ncase_params: {sample: [1, 2]}",
            "case_params.sample: expected a mapping",
        ),
    ],
)
def test_bad_input_gives_one_line_error_naming_the_key(text, expected):
    with pytest.raises(cfg.ConfigError) as err:
        load(text)
    message = str(err.value)
    assert expected in message
    assert "\n" not in message


@pytest.mark.parametrize(
    "assignment, suggestion",
    [
        # word parts within the section first: not 'dt_fraction', the closest spelling
        ("dem.friction=0.3", "(did you mean 'friction_grain_grain' or 'friction_grain_wall'?)"),
        ("dem.wall_friction=0.3", "(did you mean 'friction_grain_wall'?)"),
        ("dem.fricton_grain_grain=0.3", "(did you mean 'friction_grain_grain'?)"),
        ("dem.k0_tol=0.1", "(did you mean 'k0_tolerance'?)"),
        ("run.max_iteration=3", "(did you mean 'max_iterations'?)"),
        # then the other sections, named with theirs
        ("dem.seed=3", "(did you mean 'run.seed'?)"),
        ("run.grains=30", "(did you mean 'case_params.sample.grains'?)"),
        ("case_params.seed=3", "(did you mean 'run.seed'?)"),
        # then the closest spelling; nothing when nothing is close
        ("material.densty=2000", "(did you mean 'density'?)"),
        ("dem.xyz=1", "'dem.xyz'; allowed: friction_grain_grain"),
    ],
)
def test_did_you_mean_names_the_keys_meant(assignment, suggestion):
    with pytest.raises(cfg.ConfigError) as err:
        resolve("disk_dissolution", None, [assignment])
    assert str(err.value).startswith(f"unknown key '{assignment.partition('=')[0]}'")
    assert suggestion in str(err.value)


def test_alias_bombs_are_refused_before_they_expand():
    """A "billion laughs" value (9 aliases per level over 9 levels, 9⁹ leaves) is refused
    at its 21st alias, in milliseconds; a few aliases are fine."""
    import time

    lines = ["case: disk_dissolution", "x0: &x0 [1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    lines += [f"x{k}: &x{k} [{', '.join([f'*x{k - 1}'] * 9)}]" for k in range(1, 9)]
    lines.append("case_params: {radii: *x8}")
    start = time.perf_counter()
    with pytest.raises(cfg.ConfigError, match="more than 20 aliases"):
        load("\n".join(lines))
    assert time.perf_counter() - start < 1.0
    few = "case: disk_dissolution\nr: &r [4.2e-4, 3.0e-4]\ncase_params: {radii: *r, fractions: [0.5, 0.5]}"
    with pytest.raises(cfg.ConfigError, match="unknown key 'r'"):  # parsed, then validated
        load(few)


def test_literal_choices_are_enforced():
    @dataclasses.dataclass(frozen=True, slots=True)
    class P:
        shape: Literal["disk", "square"] = cfg.param("disk", "1", "grain shape")
        sizes: tuple[float, ...] = cfg.param((1.0, 2.0), "m", "sizes", gt=0.0)

    assert cfg.parse_section(P, {"sizes": [3, 4.5]}, "case_params").sizes == (3.0, 4.5)
    with pytest.raises(
        cfg.ConfigError,
        match=r"case_params.shape: 'circle' is not allowed; choose one of disk, square",
    ):
        cfg.parse_section(P, {"shape": "circle"}, "case_params")
    with pytest.raises(cfg.ConfigError, match=r"case_params.sizes\[1\] = -1.0 is out of range"):
        cfg.parse_section(P, {"sizes": [1, -1]}, "case_params")
