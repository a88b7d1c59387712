"""pfdem's version and the platform a run is computed on, stored in every run file and
checkpoint (a module of its own, at the bottom of the layers, so that the run files' writers
need not import the package's face)."""

import functools
import importlib.metadata
import platform
import subprocess
from pathlib import Path

__version__ = "0.1.0"

#: the libraries whose release can change a run's numbers
LIBRARIES = ("numpy", "scipy", "numba", "llvmlite", "scikit-fem", "xarray", "netCDF4")


@functools.cache
def provenance() -> dict[str, str]:
    """What a run's numbers depend on besides its config: the commit of pfdem's sources,
    the operating system, the CPU and the CPU numba compiles for (its SIMD width sets the
    order of the compiled reductions), and the releases of the numerical libraries. Two runs
    of one config agree bit for bit where these agree (docs/campaigns.md, "Reproducibility")."""
    return {
        "source_commit": source_commit(),
        "platform": f"{platform.platform()}, Python {platform.python_version()}",
        "cpu": _cpu_model(),
        "compiled_for": _compiled_for(),
        "libraries": " ".join(f"{name}={_release(name)}" for name in LIBRARIES),
    }


def source_commit() -> str:
    """``git describe --always --dirty`` of pfdem's sources, "unknown" outside a checkout."""
    sources = Path(__file__).resolve().parents[1]
    if not (sources / ".git").exists():
        return "unknown"
    try:
        out = subprocess.run(
            ["git", "-C", str(sources), "describe", "--always", "--dirty"],
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() or "unknown"


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


def _compiled_for() -> str:
    try:
        import llvmlite.binding as llvm
    except ImportError:
        return "unknown"
    return llvm.get_host_cpu_name()


def _release(name: str) -> str:
    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return "absent"
