"""
A run from Python: disks dissolved in the oedometer
===================================================

The API (:mod:`pfdem.api`, ``import pfdem``) gives a case's config as ``pfdem defaults``
writes it, with changes by their dotted keys, runs it into a run file and opens that file as
an :class:`xarray.Dataset` whose variables carry their units. Here the DEM-only
``disk_dissolution`` case (paper appendix D): 60 disks, 15 % of them shrinking by 5 % of the
mean radius per iteration, each step relaxed to equilibrium under the constant top load.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

import pfdem

config = pfdem.defaults(
    "disk_dissolution",
    "quick",
    {
        "case_params.sample.grains": 60,
        "case_params.radius_step": 0.05,
        "case_params.target_dissolved": 0.4,
    },
)
run = pfdem.run(config, Path(tempfile.mkdtemp()) / "disks.nc")
print(f"{run.sizes['iteration']} records, {int(run['converged'].sum())} relaxations converged")

# %%
# k0 and the vertical strain against the dissolved fraction of the dissolvable surface.
fig, axes = plt.subplots(1, 2, figsize=(8, 3.2), layout="constrained")
x = run["dissolved_fraction"]
for ax, name in zip(axes, ("k0", "vertical_strain"), strict=True):
    ax.plot(x, run[name], "o-", ms=3)
    ax.set_xlabel(f"dissolved fraction [{x.attrs['units']}]")
    ax.set_ylabel(f"{name} [{run[name].attrs['units']}]")
    ax.grid(alpha=0.3)
fig.suptitle("disk_dissolution, 60 disks, one run")
plt.show()
