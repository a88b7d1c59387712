"""Pressure solution (paper §4): Andrade exponent, mass drift, cost per iteration.

Runs the case ``pressure_solution_two_grains`` (profile ``paper`` by default: Table 2, 8 nodes
per w_slope) in-process and prints one JSON object per line: the Andrade exponent m of the
``free`` estimator (ε₀ + k·t^m, 0 < m ≤ 1, on the late half of the run) with its 95 %
interval, the residual of the paper's estimator (m = 1/3, no ε₀, after the first 20 % of the
records) beside the free fit's, the relative drift of Σ∫η + ∫c over the run,
the fraction of iterations whose strain decreased, and the wall seconds per iteration.
Then the 30-grain case ``pressure_solution_multigrain`` (profile ``paper``: Table 3, 50
iterations): its seconds per iteration, relative mass drift, final strain and the same
Andrade fit. The paper reports ε ∝ t^{1/3} at late times.

Run: python benchmarks/pressure_solution.py [strain.png] [--iterations 200] [--profile paper]
[--set case_params.separation=false] [--multigrain-iterations 50] [--multigrain-profile paper]
(``--multigrain-iterations 0`` skips the 30-grain run). The optional PNG is a log-log plot of
the two-grain strain against time.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from analysis import andrade
from pfdem import resolution
from pfdem.cases import pressure_solution_multigrain as multigrain
from pfdem.cases import pressure_solution_two_grains as case

CASE = "pressure_solution_two_grains"
LATE_FRACTION = 0.5


def _emit(name: str, value, unit: str) -> None:
    print(json.dumps({"name": name, "value": value, "unit": unit}), flush=True)


def run(
    profile: str, iterations: int, sets=(), module=case, name=CASE
) -> tuple[list[dict], float, float]:
    """Records of every iteration, the build time and the mean seconds per iteration."""
    config = resolution.resolve(name, profile, [*sets, f"run.max_iterations={iterations}"])
    start = time.perf_counter()
    state = module.build(config)
    built = time.perf_counter() - start
    records = [module.record(state)]
    start = time.perf_counter()
    for _ in range(iterations):
        state = module.step(state, config)
        records.append(module.record(state))
    return records, built, (time.perf_counter() - start) / iterations


def report_multigrain(profile: str, iterations: int) -> None:
    """The 30-grain run's cost, mass drift, strain and Andrade fit."""
    records, built, per_iteration = run(
        profile, iterations, module=multigrain, name="pressure_solution_multigrain"
    )
    t = np.array([r["time"] for r in records])
    eps = np.array([r["vertical_strain"] for r in records])
    total = np.array([r["mass_total"] for r in records])
    _emit("psmg_build_seconds", built, "s")
    _emit("psmg_seconds_per_iteration", per_iteration, "s")
    _emit(f"psmg_seconds_{iterations}_iterations", per_iteration * iterations, "s")
    _emit("psmg_mass_drift_max", float(np.max(np.abs(total - total[0])) / total[0]), "1")
    _emit("psmg_final_time", float(t[-1]), "s")
    _emit("psmg_final_strain", float(eps[-1]), "1")
    _emit("psmg_strain_decreasing_fraction", float(np.mean(np.diff(eps) < 0)), "1")
    _emit("psmg_phase_variables_max", int(max(r["phase_variables"] for r in records)), "1")
    _emit("psmg_dem_not_converged", int(sum(1 - r["converged"] for r in records)), "1")
    free = andrade.free(t, eps, late_fraction=LATE_FRACTION)
    fixed = andrade.paper(t, eps)
    _emit("psmg_andrade_m", free.m, "1")
    _emit("psmg_andrade_m_ci95_low", free.m_low, "1")
    _emit("psmg_andrade_m_ci95_high", free.m_high, "1")
    _emit("psmg_andrade_residual_rms_free", free.residual_rms, "1")
    _emit("psmg_andrade_residual_rms_m_one_third", fixed.residual_rms, "1")


def plot(path: Path, t: np.ndarray, eps: np.ndarray, fitted: andrade.AndradeFit) -> None:
    """Log-log strain against time, with the free and the paper's fits on their windows."""
    fig = Figure(figsize=(5, 4), layout="constrained")
    ax = fig.add_subplot()
    ok = (t > 0) & (eps > 0)
    ax.loglog(t[ok], eps[ok], ".", ms=3, label="two-grain run")
    late = t[t >= fitted.t_start]
    ax.loglog(late, fitted.eps0 + fitted.k * late**fitted.m, "-", label=f"fit m = {fitted.m:.3f}")
    fixed = andrade.paper(t, eps)
    window = t[t >= fixed.t_start]
    ax.loglog(window, fixed.k * window ** (1 / 3), "--", label="paper, m = 1/3")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("vertical strain")
    ax.legend()
    fig.savefig(path, dpi=120)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("png", nargs="?", help="write a log-log plot of strain vs time here")
    parser.add_argument("--iterations", type=int, default=200)
    parser.add_argument("--profile", default="paper")
    parser.add_argument(
        "--set", action="append", default=[], metavar="SECTION.KEY=VALUE", help="override"
    )
    parser.add_argument("--multigrain-iterations", type=int, default=50)
    parser.add_argument("--multigrain-profile", default="paper")
    args = parser.parse_args()

    records, built, per_iteration = run(args.profile, args.iterations, args.set)
    t = np.array([r["time"] for r in records])
    eps = np.array([r["vertical_strain"] for r in records])
    total = np.array([r["mass_total"] for r in records])

    free = andrade.free(t, eps, late_fraction=LATE_FRACTION)
    fixed = andrade.paper(t, eps)
    _emit("ps2g_andrade_m", free.m, "1")
    _emit("ps2g_andrade_m_ci95_low", free.m_low, "1")
    _emit("ps2g_andrade_m_ci95_high", free.m_high, "1")
    _emit("ps2g_andrade_residual_rms_free", free.residual_rms, "1")
    _emit("ps2g_andrade_residual_rms_m_one_third", fixed.residual_rms, "1")
    _emit("ps2g_final_time", float(t[-1]), "s")
    _emit("ps2g_final_strain", float(eps[-1]), "1")
    _emit("ps2g_strain_decreasing_fraction", float(np.mean(np.diff(eps) < 0)), "1")
    _emit("ps2g_mass_drift_max", float(np.max(np.abs(total - total[0])) / total[0]), "1")
    _emit("ps2g_build_seconds", built, "s")
    _emit("ps2g_seconds_per_iteration", per_iteration, "s")
    _emit(f"ps2g_seconds_{args.iterations}_iterations", per_iteration * args.iterations, "s")
    if args.png:
        plot(Path(args.png), t, eps, free)
    if args.multigrain_iterations > 0:
        report_multigrain(args.multigrain_profile, args.multigrain_iterations)


if __name__ == "__main__":
    main()
