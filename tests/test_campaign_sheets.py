"""Campaign definitions and run sheets (analysis.campaigns): a sheet that cannot be run is
refused with one line naming it, every committed sheet validates, and the runs keep the names
main's common.smk gave them (tests/data/run_names.json, recorded before the move)."""

import json
import shlex
import shutil
from pathlib import Path

import pytest

from analysis import campaigns

NAMES = json.loads((Path(__file__).parent / "data" / "run_names.json").read_text())


@pytest.mark.parametrize("name", sorted(NAMES))
def test_every_committed_campaign_validates_and_keeps_its_run_names(name):
    spec = campaigns.definition(name)
    assert sorted(NAMES[name]) == sorted(spec["profiles"])
    for profile, names in NAMES[name].items():
        assert list(campaigns.load(name, profile)["runs"]) == names


def test_the_recorded_names_cover_every_committed_campaign_one_per_row():
    sheets = sorted(campaigns.ROOT.glob("*/runs.tsv"))
    assert {p.parent.name for p in sheets} == set(NAMES)
    rows = sum(len(p.read_text().splitlines()) - 1 for p in sheets)  # one run per row
    assert rows == 686
    assert sum(len(n) for c in NAMES.values() for n in c.values()) == rows


@pytest.fixture
def acid(tmp_path):
    """A copy of the campaign schemas and of the acid campaign, whose sheet a test rewrites."""
    for schema in ("campaign.schema.yaml", "runs.schema.yaml"):
        shutil.copy(campaigns.ROOT / schema, tmp_path / schema)
    shutil.copytree(campaigns.ROOT / "acid", tmp_path / "acid")
    return tmp_path


def _write(root, text):
    (root / "acid" / "runs.tsv").write_text(text.replace(" ", "\t"))


SHEET = "profile shape fraction seed\nsmoke square 0.15 0\nquick disk 0.05 0\npaper disk 0.05 0\n"


@pytest.mark.parametrize(
    "text, message",
    [
        (
            "profile shape fraction seed colour\nsmoke square 0.15 0 red\n",
            "campaign 'acid': runs.tsv has columns ['colour'] that are not in campaign.yaml's 'columns'",
        ),
        (
            "shape fraction seed\nsquare 0.15 0\n",
            "campaign 'acid': runs.tsv has no 'profile' column",
        ),
        (
            "profile shape fraction seed\nsmoke square 0.15 0\nquick disk 0.05 0\n",
            "campaign 'acid': runs.tsv has no row for profile 'paper'",
        ),
        (
            SHEET + "quik disk 0.05 1\n",
            "campaign 'acid': runs.tsv has rows of profiles ['quik'], "
            "which campaign.yaml's 'profiles' does not define",
        ),
        (
            SHEET.replace("quick disk 0.05 0", "quick disk 0.05 one"),
            "campaign 'acid': runs.tsv row 2 (line 3), column 'seed': 'one' is not of type 'integer'",
        ),
        (
            SHEET.replace("paper disk 0.05", "paper disk five"),
            "campaign 'acid': runs.tsv row 3 (line 4), column 'fraction': 'five' is not of type 'number'",
        ),
        (
            SHEET.replace("smoke square", "smoke 'square;rm'"),
            "campaign 'acid': runs.tsv row 1 (line 2), column 'shape': \"'square;rm'\" does not match "
            "'^[a-z][a-z0-9_]*$'",
        ),
        (
            SHEET + "quick disk 0.05 0\n",
            "campaign 'acid': runs.tsv rows [2, 4] are the same run written twice",
        ),
        (
            SHEET.replace("0.05 0\npaper", "nan 0\npaper"),
            "campaign 'acid': runs.tsv row 2 (line 3), column 'fraction': 'nan' is not of type 'number'",
        ),
    ],
)
def test_a_sheet_that_cannot_be_run_is_refused_naming_where(acid, text, message):
    _write(acid, text)
    with pytest.raises(campaigns.CampaignError) as err:
        campaigns.load("acid", "quick", acid)
    assert str(err.value) == message


def test_an_empty_cell_is_refused_naming_its_column(acid):
    _write(acid, SHEET.replace("quick disk 0.05 0", "quick disk  0"))
    with pytest.raises(
        campaigns.CampaignError,
        match=r"^campaign 'acid': runs.tsv row 2 "
        r"\(line 3\), column 'fraction': '' is not of type 'number'$",
    ):
        campaigns.load("acid", "quick", acid)


def test_a_column_without_a_declared_type_is_refused(acid):
    path = acid / "acid" / "campaign.yaml"
    path.write_text(path.read_text().replace("columns:", "columns:\n  colour: dem.colour"))
    _write(acid, "profile shape fraction seed colour\nsmoke square 0.15 0 red\n")
    with pytest.raises(
        campaigns.CampaignError,
        match=r"^campaign 'acid': runs.tsv has columns "
        r"\['colour'\] whose type campaigns/runs.schema.yaml does not declare$",
    ):
        campaigns.load("acid", "quick", acid)


def test_a_profile_the_campaign_does_not_define_is_refused(acid):
    with pytest.raises(campaigns.CampaignError, match="^campaign 'acid' has no profile 'huge'$"):
        campaigns.load("acid", "huge", acid)


def test_a_campaign_definition_off_its_schema_is_refused_naming_the_key(acid):
    path = acid / "acid" / "campaign.yaml"
    path.write_text(path.read_text().replace("case:", "kase:"))
    with pytest.raises(campaigns.CampaignError, match="^campaign 'acid': campaign.yaml at "):
        campaigns.load("acid", "quick", acid)
    with pytest.raises(campaigns.CampaignError, match="^campaign 'missing' has no definition"):
        campaigns.load("missing", "quick", acid)


def test_a_run_sets_the_case_profile_the_overrides_and_its_row_each_quoted():
    acid = campaigns.load("acid", "quick")
    run = "shape~square_fraction~0.15_seed~1"
    words = shlex.split(campaigns.set_arguments(acid, "quick", run))
    settings = acid["definition"]["profiles"]["quick"]
    expected = ["--profile", settings["case_profile"]] if "case_profile" in settings else []
    for key, value in settings.get("set", {}).items():
        expected += ["--set", f"{key}={value}"]
    expected += [
        "--set",
        "case_params.sample.dissolvable_shape=square",
        "--set",
        "case_params.sample.dissolvable_fraction=0.15",
        "--set",
        "run.seed=1",
    ]
    assert words == expected


def test_a_campaign_targets_its_gathered_file_sheet_figures_and_pictures():
    smoke = campaigns.load("smoke", "smoke")
    spec = smoke["definition"]
    files = campaigns.targets("smoke", smoke, "out", "gif")
    assert files[:2] == ["out/smoke/gathered.nc", "out/smoke/runs.tsv"]
    figures = [f"out/smoke/figures/{f['name']}.png" for f in spec.get("figures", [])]
    assert files[2 : 2 + len(figures)] == figures
    assert len(files) == (
        2
        + len(figures)
        + 2 * ("summary" in spec)
        + ("andrade" in spec)
        + 2 * bool(spec.get("pictures"))
    )
