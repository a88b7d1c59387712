"""The README's command blocks do what it says: each block that takes under a minute runs, in
order, in a fresh folder (``pfdem`` and ``python`` being this interpreter's)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SLOW = {
    'pip install -e ".[campaigns]" && snakemake --cores 2': "the install and the main job",
    'pip install -e ".[test]" && python -m pytest -q': "the install and the whole test suite",
    'pip install -e ".[docs]" && sphinx-build': "the install and the documentation build",
    "snakemake --cores 2 --configfile campaigns/paper.yaml": "the paper profile, hours",
}
"""Blocks of more than a minute, by their first line's start, and why they are not run."""


def blocks() -> list[tuple[str, str]]:
    """The README's fenced ``bash`` and ``python`` blocks, (language, text), in order."""
    text = (ROOT / "README.md").read_text()
    return re.findall(r"^```(bash|python)\n(.*?)^```$", text, flags=re.M | re.S)


def _cfchecker() -> bool:
    """Whether the CF checker runs here (installed, with its UDUNITS-2 library)."""
    try:
        from cfchecker import cfchecks  # noqa: F401
    except (ImportError, OSError):
        return False
    return shutil.which("cfchecks") is not None


def test_every_readme_block_is_run_or_named_slow():
    firsts = [body.lstrip() for _, body in blocks()]
    for start in SLOW:
        assert sum(f.startswith(start) for f in firsts) == 1, start


def test_the_short_readme_blocks_run(tmp_path):
    (tmp_path / "tests").mkdir()
    (tmp_path / "tests" / "data").symlink_to(ROOT / "tests" / "data")
    prelude = (
        f'pfdem() {{ {sys.executable!r} -m pfdem "$@"; }}\n'
        f'python() {{ {sys.executable!r} "$@"; }}\nset -e\n'
    )
    ran = 0
    for language, body in blocks():
        if any(body.lstrip().startswith(start) for start in SLOW):
            continue
        if body.lstrip().startswith("cfchecks") and not _cfchecker():
            continue
        if language == "bash":
            command = ["bash", "-c", prelude + body]
        else:
            command = [sys.executable, "-c", body]
        done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, (body, done.stdout[-2000:], done.stderr[-2000:])
        if body.lstrip().startswith("cfchecks"):
            assert re.search(
                r"ERRORS detected: 0\nWARNINGS given: 0\nINFORMATION messages: 0", done.stdout
            ), done.stdout[-2000:]
        ran += 1
    assert ran >= 4
    assert (tmp_path / "runs" / "acid.nc").is_file() and (tmp_path / "k0.png").is_file()
