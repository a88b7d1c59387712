"""numba's cache of the DEM kernels is kept whole across their modules (pfdem.dem.kernels.jit)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from pfdem.dem import kernels
from pfdem.dem.kernels import jit


def test_the_stamp_follows_the_source_of_every_kernel_module(tmp_path, monkeypatch):
    copy = tmp_path / "kernels"
    shutil.copytree(jit.HERE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(jit, "HERE", copy)
    before = jit.stamp()
    assert len(before) == 16
    for name in ("law.py", "algebra.py"):  # a callee's module, not the caller's
        source = copy / name
        source.write_text(source.read_text() + "\n# an edit\n")
        after = jit.stamp()
        assert after != before
        before = after


def test_a_cache_filled_under_another_stamp_loses_the_kernels(tmp_path):
    """Every cached function of a kernel module goes, the other files stay; under the same
    stamp nothing goes."""
    kept = ["other.f-1.py311.nbi", "law.cpython-311.pyc"]
    stale = [
        "law.contact_law-40.py311.nbi",
        "law.contact_law-40.py311.1.nbc",
        "step.advance-120.py311.nbi",
        "step.advance-120.py311.2.nbc",
    ]
    for name in kept + stale:
        (tmp_path / name).write_bytes(b"")
    (tmp_path / jit.STAMP).write_text("0" * 16)
    assert jit.cached([tmp_path])
    removed = jit.refresh([tmp_path])
    assert sorted(path.name for path in removed) == sorted(stale)
    assert sorted(path.name for path in tmp_path.iterdir()) == sorted([*kept, jit.STAMP])
    assert (tmp_path / jit.STAMP).read_text() == jit.stamp()
    assert not jit.cached([tmp_path])
    (tmp_path / stale[0]).write_bytes(b"")  # compiled under the current sources
    assert jit.refresh([tmp_path]) == []
    assert jit.cached([tmp_path])
    assert jit.refresh([tmp_path / "new"]) == []  # no stamp yet: it is written
    assert (tmp_path / "new" / jit.STAMP).read_text() == jit.stamp()


def test_importing_the_kernels_refreshes_the_folder_numba_caches_them_in(tmp_path):
    """In fresh processes with their own NUMBA_CACHE_DIR (importing compiles nothing)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    script = "from pfdem.dem import kernels; print(*kernels.cache_folders(), sep='\\n')"

    def folders():
        done = subprocess.run(
            [sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True
        )
        return [Path(line) for line in done.stdout.splitlines()]

    (folder,) = folders()
    assert folder.is_relative_to(tmp_path)
    assert (folder / jit.STAMP).read_text() == jit.stamp()
    (folder / "law.contact_law-40.py311.nbi").write_bytes(b"")
    assert folders() == [folder]
    assert (folder / "law.contact_law-40.py311.nbi").exists()  # the same sources
    (folder / jit.STAMP).write_text("0" * 16)
    assert folders() == [folder]
    assert not (folder / "law.contact_law-40.py311.nbi").exists()
    assert (folder / jit.STAMP).read_text() == jit.stamp()


def test_the_kernels_are_cached_beside_their_sources_here():
    """This process's folder is numba's (the in-tree one or NUMBA_CACHE_DIR's), stamped."""
    (folder,) = kernels.cache_folders()
    assert (folder / jit.STAMP).read_text() == jit.stamp()
