"""
A tiny oedometer sample and its k0
==================================

The sample every oedometer case starts from (:func:`pfdem.dem.sample.generate`, paper §3.1),
at 40 grains instead of 300: disks of the paper's size classes with 15 % of the surface in
dissolvable disks, placed at random in a loose box, loaded frictionless under the top line
force, turned into 80-gons and loaded again. Then friction is switched on and the sample is
relaxed, as the cases do, and its observables are measured (:func:`pfdem.dem.measure`):
k0 = σ_II/σ_I, the ratio of the horizontal to the vertical stress.
"""

import dataclasses

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection, PolyCollection

from pfdem import dem
from pfdem.config import DEMParams, MaterialParams, SampleParams
from pfdem.dem.sample import generate
from pfdem.dem.walls import box
from pfdem.state import DISSOLVABLE

material, settings = MaterialParams(), DEMParams()
params = SampleParams(grains=40, dissolvable_fraction=0.15)
sample = generate(material, settings, np.random.default_rng(0), params)
built = dem.measure(sample.grains, sample.walls, sample.contacts)
print(
    f"built: {sample.grains.count} grains, k0 = {built.k0:.3f} (frictionless loadings), "
    f"converged: {sample.converged}"
)

# %%
# Friction on (μ = 0.5 between grains), relaxed to equilibrium under the same top force.

stage = dem.relax(sample.packing, material, dataclasses.replace(settings, friction_grain_grain=0.5))
m = dem.measure(stage.grains, stage.walls, stage.contacts, built.height)
print(
    f"with friction: k0 = {m.k0:.3f}, σ_I = {m.sigma_1:.0f} N/m, σ_II = {m.sigma_2:.0f} N/m, "
    f"compacity {m.compacity_net:.3f}, coordination {m.coordination:.2f}, "
    f"{stage.steps} steps, converged: {stage.converged}"
)

# %%
# The configuration: undissolvable grains grey, dissolvable ones orange, the grain–grain
# normal forces as lines between the centroids, their width proportional to the force.

g, c = stage.grains, stage.contacts
outlines = dem.world_vertices(g) * 1e3  # mm
pair = c.j >= 0
chains = np.stack([g.position[c.i[pair]], g.position[c.j[pair]]], axis=1) * 1e3
x0, x1, y0, y1 = np.array(box(stage.walls)) * 1e3
fig, ax = plt.subplots(figsize=(5, 4))
colours = np.where(g.kind == DISSOLVABLE, "tab:orange", "0.75")
ax.add_collection(PolyCollection(outlines, facecolors=colours, edgecolors="0.3", linewidths=0.5))
ax.add_collection(
    LineCollection(chains, linewidths=4 * c.fn[pair] / c.fn[pair].max(), colors="tab:red")
)
ax.plot([x0, x1, x1, x0, x0], [y1, y1, y0, y0, y1], "k-", lw=1.5)
ax.set_aspect("equal")
ax.set_xlabel("x (mm)")
ax.set_ylabel("y (mm)")
ax.set_title(f"{g.count} grains, k0 = {m.k0:.2f}")
fig.tight_layout()
