"""
Hertz overlap of two disks
==========================

Two equal disks stacked in a narrow oedometer box are pressed by the force-controlled top
wall. At equilibrium the force between them equals the wall force F, and their overlap is the
Hertz closed form δ = (F/k)^{2/3}, k = 4/3·Y*·√R*, with R* = R/2 and 1/Y* = 2(1 − ν²)/Y for
two grains of one material. The overlap found by the DEM (:func:`pfdem.dem.relax`, the
contact list of the stage it returns) is compared with it over two decades of force.
"""

import matplotlib.pyplot as plt
import numpy as np

from pfdem import dem
from pfdem.config import DEMParams, MaterialParams
from pfdem.state import Contacts, Packing

material = MaterialParams()  # Y = 70 GPa, ν = 0.3, ρ = 2500 kg/m³
settings = DEMParams(friction_grain_grain=0.0)
R = 300e-6  # m
ystar = material.young_modulus / (2 * (1 - material.poisson_ratio**2))
k = 4 / 3 * ystar * np.sqrt(R / 2)  # N/m^1.5


def pressed(force: float) -> tuple[float, float]:
    """Overlap (m) of the two disks and the force (N) between them at equilibrium under the
    top force ``force`` (N)."""
    grains = dem.disks(
        position=np.array([[0.0, R], [0.0, 3 * R]]),
        radius=np.array([R, R]),
        density=4 / 3 * material.density * R,  # σ of a projected sphere, kg/m²
        kind=np.zeros(2, int),
    )
    walls = dem.oedometer(-1.05 * R, 1.05 * R, 0.0, 4 * R, top_force=force)
    stage = dem.relax(Packing(grains, walls, Contacts.empty()), material, settings)
    pair = stage.contacts.j >= 0
    return float(stage.contacts.overlap[pair][0]), float(stage.contacts.fn[pair][0])


# %%
# Relax the pair under each force and compare with the closed form, of the target force and
# of the contact force the stage ended with (the top wall holds its target within
# ``dem.force_tolerance``).

forces = np.geomspace(0.1, 10.0, 5)  # N
found = np.array([pressed(f) for f in forces])
closed = (forces / k) ** (2 / 3)
for f, (delta, fn), d in zip(forces, found, closed, strict=True):
    print(
        f"F = {f:5.2f} N: δ = {delta * 1e6:6.4f} µm, closed form {d * 1e6:6.4f} µm "
        f"({delta / d - 1:+.1e}); contact force {fn:.4f} N, whose closed form gives "
        f"{(fn / k) ** (2 / 3) * 1e6:6.4f} µm ({delta / (fn / k) ** (2 / 3) - 1:+.1e})"
    )

# %%
# The overlap follows F^{2/3} over the whole range.

fine = np.geomspace(forces[0], forces[-1], 100)
fig, ax = plt.subplots(figsize=(5, 3.5))
ax.loglog(fine, (fine / k) ** (2 / 3) * 1e6, label="Hertz: δ = (F/k)$^{2/3}$")
ax.loglog(forces, found[:, 0] * 1e6, "o", label="pfdem.dem.relax")
ax.set_xlabel("force between the disks F (N)")
ax.set_ylabel("overlap δ (µm)")
ax.legend()
fig.tight_layout()
