"""The structured Q1 mesh of the sample rectangle and every operator assembled on it once.

:func:`setup` builds a :class:`Context`: the scikit-fem quadrilateral mesh (``MeshQuad.
init_tensor``) sized by the interface resolution, its Q1 basis, the lumped mass, the
unit-coefficient stiffness, the DCT-I spectrum of the η diffusion operator and the probe
operator. :func:`assemble_diffusion` turns a heterogeneous κ_c map into the solute operator;
the caller rebuilds it only when the map changes.

Nodes are numbered in image order (k = iy·nx + ix, row 0 at y_min), so a nodal vector
reshaped to (ny, nx) is an image (:func:`to_image`, :func:`to_nodal`); cells likewise
(e = iy·(nx−1) + ix).

Why a spectrum: with the lumped mass M_L and zero-flux boundaries, the Q1 operator
M_L⁻¹K = (M_L⁻¹K)ₓ⊗(M_L⁻¹M)ᵧ + (M_L⁻¹M)ₓ⊗(M_L⁻¹K)ᵧ on a uniform grid is diagonalised by the
DCT-I in each direction, with eigenvalues μₓνᵧ + νₓμᵧ, μ = 2(1 − cos θ)/d², ν = (2 + cos θ)/3,
θ = πk/(n − 1). The exact η diffusion flow exp(−tLκM_L⁻¹K) is then two transforms.

======  ======================================================
symbol  meaning
======  ======================================================
N, E    nodes ny·nx, cells (ny−1)·(nx−1)
Q       probe points
M_L     lumped mass: nodal areas ∫φ_i, m²
K       stiffness ∫∇φ_i·∇φ_j (unit coefficient), 1
K_c     solute stiffness ∫κ_c∇φ_i·∇φ_j, m²/s
λ       eigenvalues of M_L⁻¹K, 1/m²
ρ       bound on the spectral radius of M_L⁻¹K_c, 1/s
======  ======================================================
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.fft
import scipy.sparse as sp
import skfem
from skfem.helpers import dot, grad

from pfdem.config import PhaseFieldParams
from pfdem.phasefield.interface import nodes_per_width, slope_width
from pfdem.resources import MESH_BYTES_PER_NODE, check_fits


@dataclass(frozen=True, slots=True)
class Context:
    """Mesh, basis and the operators reused by every phase-field step (never mutated)."""

    mesh: skfem.MeshQuad
    basis: skfem.CellBasis
    shape: tuple[int, int]  # (ny, nx)
    spacing: tuple[float, float]  # (dx, dy) m
    xs: np.ndarray  # (nx,) m   node abscissae
    ys: np.ndarray  # (ny,) m   node ordinates
    x: np.ndarray  # (N, 2) m   node coordinates, image order
    mass: np.ndarray  # (N,) m²  lumped nodal areas
    stiffness: sp.csr_matrix  # (N, N) 1  unit-coefficient Q1 stiffness
    eigenvalues: np.ndarray  # (ny, nx) 1/m²  spectrum of M_L⁻¹K in the DCT-I basis
    cells: np.ndarray  # (E, 4) int  nodes of each cell, in the basis' local order
    cell_shape: np.ndarray  # (4, nq)  shape functions at the quadrature points
    cell_stiffness: np.ndarray  # (nq, 16) m⁰  ∇φ_a·∇φ_b·weight per quadrature point
    scatter: tuple[np.ndarray, np.ndarray, np.ndarray]  # CSR indptr, indices, entry map
    probe_points: np.ndarray  # (Q, 2) m
    probes: sp.csr_matrix  # (Q, N)  nodal vector -> values at the probe points

    @property
    def n_nodes(self) -> int:
        return self.shape[0] * self.shape[1]

    @property
    def n_cells(self) -> int:
        return (self.shape[0] - 1) * (self.shape[1] - 1)


@dataclass(frozen=True, slots=True)
class Diffusion:
    """The solute operator of one κ_c map, restricted to the nodes it couples."""

    active: np.ndarray  # (A,) int  nodes with a non-zero K_c row (κ_c > 0 in a cell around)
    matrix: sp.csr_matrix  # (A, A) m²/s  K_c on the active nodes
    mass: np.ndarray  # (A,) m²  lumped areas of the active nodes
    rho: float  # 1/s  Gershgorin bound of the spectral radius of M_L⁻¹K_c
    n_nodes: int  # N of the mesh it was assembled on


def _fast_count(n: int) -> int:
    """Smallest node count ≥ n whose DCT-I (an FFT of length 2(n−1)) is fast."""
    m = max(n, 2)
    while scipy.fft.next_fast_len(2 * (m - 1), real=True) != 2 * (m - 1):
        m += 1
    return m


@skfem.BilinearForm
def _laplace(u, v, _):
    return dot(grad(u), grad(v))


@skfem.BilinearForm
def _mass(u, v, _):
    return u * v


def _spectrum(n: int, d: float) -> tuple[np.ndarray, np.ndarray]:
    """1-D factors μ = 2(1 − cos θ)/d² (M_L⁻¹K) and ν = (2 + cos θ)/3 (M_L⁻¹M) of DCT-I modes."""
    cos = np.cos(np.pi * np.arange(n) / (n - 1))
    return 2.0 * (1.0 - cos) / d**2, (2.0 + cos) / 3.0


def setup(
    extent: tuple[float, float, float, float],
    params: PhaseFieldParams,
    *,
    shape: tuple[int, int] | None = None,
    probes: np.ndarray | None = None,
) -> Context:
    """Mesh the rectangle and assemble everything a step reuses.

    Parameters
    ----------
    extent : (x_min, x_max, y_min, y_max), m
    params : the interface width √(κ/2h) and ``nodes_per_width`` give the spacing when
        ``shape`` is None (node counts rounded up to fast transform sizes).
    shape : (ny, nx) node counts, optional.
    probes : (Q, 2) m, points where diagnostics sample the source energies.

    Warns (``warnings.warn``) when the mesh has fewer than 4 nodes per w_slope.
    """
    x0, x1, y0, y1 = (float(v) for v in extent)
    if not all(math.isfinite(v) for v in (x0, x1, y0, y1)) or x1 <= x0 or y1 <= y0:
        raise ValueError(f"extent must be finite (x_min, x_max, y_min, y_max), got {extent}")
    if shape is None:
        target = slope_width(params.gradient_coefficient, params.barrier_height)
        target /= params.nodes_per_width
        ny, nx = (math.ceil(length / target) + 1 for length in (y1 - y0, x1 - x0))
        check_fits(nx * ny * MESH_BYTES_PER_NODE, f"a phase-field mesh of {ny} × {nx} nodes")
        ny, nx = _fast_count(ny), _fast_count(nx)
    else:
        ny, nx = (int(v) for v in shape)
        if ny < 2 or nx < 2:
            raise ValueError(f"shape (ny, nx) needs at least 2 nodes each way, got {shape}")
        check_fits(nx * ny * MESH_BYTES_PER_NODE, f"a phase-field mesh of {ny} × {nx} nodes")
    xs, ys = np.linspace(x0, x1, nx), np.linspace(y0, y1, ny)
    dx, dy = xs[1] - xs[0], ys[1] - ys[0]
    kappa, h = params.gradient_coefficient, params.barrier_height
    nodes_per_width(max(dx, dy), kappa, h, stacklevel=3)

    mesh = skfem.MeshQuad.init_tensor(xs, ys)
    basis = skfem.CellBasis(mesh, skfem.ElementQuad1())
    ix = np.rint((mesh.p[0] - x0) / dx).astype(np.int64)
    iy = np.rint((mesh.p[1] - y0) / dy).astype(np.int64)
    image_of = iy * nx + ix  # skfem node -> image node
    order = np.empty_like(image_of)
    order[image_of] = np.arange(image_of.size)
    if basis.N != image_of.size or np.unique(image_of).size != image_of.size:
        raise RuntimeError("the Q1 degrees of freedom do not map one-to-one onto the grid")

    stiffness = _laplace.assemble(basis)[order][:, order].tocsr()
    mass = np.asarray(_mass.assemble(basis).sum(axis=1)).ravel()[order]
    mux, nux = _spectrum(nx, dx)
    muy, nuy = _spectrum(ny, dy)
    eigenvalues = mux[None, :] * nuy[:, None] + nux[None, :] * muy[:, None]

    cells, cell_shape, cell_stiffness = _cell_data(basis, image_of, (ny, nx), (x0, y0), (dx, dy))
    scatter = _scatter(cells, ny * nx)
    points = np.zeros((0, 2)) if probes is None else np.asarray(probes, float).reshape(-1, 2)
    if points.size and not (
        np.all((points[:, 0] >= x0) & (points[:, 0] <= x1))
        and np.all((points[:, 1] >= y0) & (points[:, 1] <= y1))
    ):
        raise ValueError(f"probe points must lie inside the extent {extent}")
    probe_matrix = (
        basis.probes(points.T).tocsc()[:, order].tocsr()
        if points.size
        else sp.csr_matrix((0, ny * nx))
    )
    grid = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    return Context(
        mesh=mesh,
        basis=basis,
        shape=(ny, nx),
        spacing=(float(dx), float(dy)),
        xs=xs,
        ys=ys,
        x=grid,
        mass=mass,
        stiffness=stiffness,
        eigenvalues=eigenvalues,
        cells=cells,
        cell_shape=cell_shape,
        cell_stiffness=cell_stiffness,
        scatter=scatter,
        probe_points=points,
        probes=probe_matrix,
    )


def _cell_data(basis, image_of, shape, origin, spacing):
    """Cells in image order and the local Q1 data of one cell, shared by all cells."""
    ny, nx = shape
    conn = image_of[basis.mesh.t.T]  # (E, 4) image nodes, the basis' local order
    corner = np.stack([conn % nx, conn // nx], axis=-1)  # (E, 4, 2) (ix, iy)
    low = corner.min(axis=1)
    local = corner - low[:, None, :]
    if not (np.all(local == local[0]) and np.allclose(basis.dx, basis.dx[:1])):
        raise RuntimeError("the cells of the structured mesh are not all alike")
    cells = np.empty_like(conn)
    cells[low[:, 1] * (nx - 1) + low[:, 0]] = conn
    shapes = np.array([np.asarray(basis.basis[a][0])[0] for a in range(4)])  # (4, nq)
    grads = np.array([basis.basis[a][0].grad[:, 0] for a in range(4)])  # (4, 2, nq)
    weight = basis.dx[0]  # (nq,)
    local_k = np.einsum("aiq,biq,q->qab", grads, grads, weight).reshape(weight.size, 16)
    return cells, shapes, local_k


def _scatter(cells: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR pattern of the cell couplings and where each (cell, a, b) entry lands in it."""
    rows = np.repeat(cells, 4, axis=1).ravel()
    cols = np.tile(cells, (1, 4)).ravel()
    keys, where = np.unique(rows.astype(np.int64) * n + cols, return_inverse=True)
    indptr = np.concatenate([[0], np.cumsum(np.bincount(keys // n, minlength=n))])
    return indptr, (keys % n).astype(np.int32), where.ravel()


def assemble_diffusion(ctx: Context, kappa_c: np.ndarray) -> Diffusion:
    """The solute operator ∫κ_c∇φ_i·∇φ_j of a heterogeneous map (conservative, zero-flux).

    Parameters
    ----------
    kappa_c : (N,) nodal map (interpolated by Q1 at the quadrature points) or (E,) cell map,
        m²/s, ≥ 0. Nodes whose surrounding cells all have κ_c = 0 are not coupled: solute
        neither enters nor leaves them by diffusion.
    """
    k = np.asarray(kappa_c, dtype=float)
    if k.shape == (ctx.n_nodes,):
        kq = sum(k[ctx.cells[:, a], None] * ctx.cell_shape[a] for a in range(4))  # (E, nq)
    elif k.shape == (ctx.n_cells,):
        kq = np.repeat(k[:, None], ctx.cell_shape.shape[1], axis=1)
    else:
        raise ValueError(
            f"kappa_c must have shape ({ctx.n_nodes},) (nodes) or ({ctx.n_cells},) (cells), "
            f"got {k.shape}"
        )
    if not np.all(np.isfinite(k)) or np.any(k < 0.0):
        raise ValueError("kappa_c must be finite and non-negative everywhere")
    indptr, indices, where = ctx.scatter
    local = sum(kq[:, q, None] * ctx.cell_stiffness[q] for q in range(kq.shape[1]))  # (E, 16)
    data = np.bincount(where, weights=local.ravel(), minlength=indices.size)
    full = sp.csr_matrix((data, indices, indptr), shape=(ctx.n_nodes, ctx.n_nodes))
    active = np.flatnonzero(full.diagonal() > 0.0)
    matrix = full[active][:, active].tocsr()
    mass = ctx.mass[active]
    row_sum = np.asarray(abs(matrix).sum(axis=1)).ravel()
    rho = float(np.max(row_sum / mass)) if active.size else 0.0
    return Diffusion(active=active, matrix=matrix, mass=mass, rho=rho, n_nodes=ctx.n_nodes)


def to_image(ctx: Context, values: np.ndarray) -> np.ndarray:
    """(..., N) nodal values -> (..., ny, nx) image (row 0 at y_min); a view when possible."""
    v = np.asarray(values)
    return v.reshape(*v.shape[:-1], *ctx.shape)


def to_nodal(ctx: Context, image: np.ndarray) -> np.ndarray:
    """(..., ny, nx) image -> (..., N) nodal values; a view when possible."""
    a = np.asarray(image)
    if a.shape[-2:] != ctx.shape:
        raise ValueError(f"image must end with shape {ctx.shape}, got {a.shape}")
    return a.reshape(*a.shape[:-2], ctx.n_nodes)
