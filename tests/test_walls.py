"""The wall pass (kernels/walls.py) on one wall particle and a few fluid neighbours: the
extrapolated pressure of Adami et al. (2012, Eq. 27) and the `summation` wall, whose density
follows Eq. 6 like the fluid's."""

from __future__ import annotations

import math

import numpy as np
import pytest

from jetsph.kernels.eos import tait_density, tait_pressure
from jetsph.kernels.quintic import w_value
from jetsph.kernels.walls import FILL_EXTRAPOLATED, SUMMATION, WALL_PRESSURES, wall_pass
from jetsph.models import AdamiWalls
from jetsph.open_boundaries import BUFFER_KIND
from jetsph.particles import FLUID, WALL_NO_SLIP

EVERY = np.zeros(0, dtype=np.bool_)  # the passes' `active`: every particle

H = 0.01
RHO0, C, GAMMA, P_BACK = 1.0, 50.0, 7.0, 10.0
G = (0.0, -9.81)


def _scene():
    """Wall particle 0 at the origin, four fluid particles above it with their pressures."""
    x = np.array([0.0, -0.8, 0.3, 1.1, -0.2]) * H
    y = np.array([0.0, 0.7, 1.2, 1.9, 2.4]) * H
    p = np.array([0.0, 30.0, 25.0, 21.0, 12.0])
    rho = np.array([tait_density(q, RHO0, C, GAMMA, P_BACK) for q in p])
    return x, y, p, rho


def _wall_pass(x, y, p, rho, mode: str, fill: np.ndarray, kind=None) -> dict:
    n = len(x)
    if kind is None:
        kind = np.array([WALL_NO_SLIP] + [FLUID] * (n - 1), dtype=np.int8)
    nbr = np.zeros((n, 8), dtype=np.int32)
    nbr[0, : n - 1] = np.arange(1, n)
    nbr_count = np.zeros(n, dtype=np.int32)
    nbr_count[0] = n - 1
    out = {"rho": rho.copy(), "p": p.copy(), "vol": np.zeros(n), "u": np.zeros(n), "v": np.zeros(n)}
    wall_pass(
        kind, np.zeros(n, dtype=np.int8), np.full(n, 1.1e-4), x, y, out["u"], out["v"],
        out["rho"], out["p"], out["vol"], np.zeros(n), np.zeros(n), nbr, nbr_count, 1.0 / H,
        0.0, 0.0, G[0], G[1], np.array([RHO0]), np.array([C]), np.array([GAMMA]), P_BACK,
        WALL_PRESSURES.index(mode), fill, EVERY,
    )  # fmt: skip
    return out


def test_extrapolated_wall_pressure_is_eq27():
    x, y, p, rho = _scene()
    out = _wall_pass(x, y, p, rho, "extrapolated", np.zeros(0))
    w = np.array([w_value(math.hypot(x[k], y[k]) / H, 1.0 / H**2) for k in range(1, len(x))])
    # r_wf = r_w - r_f = -(x_f, y_f)
    exact = (np.sum(p[1:] * w) + G[1] * np.sum(rho[1:] * -y[1:] * w)) / np.sum(w)
    print(f"\nEq. 27 wall pressure {out['p'][0]:.6f} Pa, by hand {exact:.6f} Pa")
    assert out["p"][0] == pytest.approx(exact, rel=1e-12)
    assert out["rho"][0] == pytest.approx(tait_density(exact, RHO0, C, GAMMA, P_BACK), rel=1e-12)


def test_summation_wall_starts_at_eq27_and_then_follows_eq6():
    """The first pass sets n_w so that the start is Eq. 27's state; when a fluid neighbour
    then moves closer, rho_w grows by m_w times the change of its kernel weight (Eq. 6) and
    p_w is Eq. 9 of rho_w."""
    x, y, p, rho = _scene()
    extrapolated = _wall_pass(x, y, p, rho, "extrapolated", np.zeros(0))
    fill = np.full(len(x), math.nan)
    first = _wall_pass(x, y, p, rho, "summation", fill)
    assert first["p"][0] == pytest.approx(extrapolated["p"][0], rel=1e-12)
    assert first["rho"][0] == pytest.approx(extrapolated["rho"][0], rel=1e-14)
    assert np.isnan(fill[1:]).all()  # fluid particles keep theirs unset
    n_w = fill[0]
    w_old = w_value(math.hypot(x[1], y[1]) / H, 1.0 / H**2)
    y2 = y.copy()
    y2[1] = 0.4 * H  # the first neighbour approaches the wall
    w_new = w_value(math.hypot(x[1], y2[1]) / H, 1.0 / H**2)
    second = _wall_pass(x, y2, p, rho, "summation", fill)
    assert fill[0] == n_w  # set once
    rho_w = first["rho"][0] + 1.1e-4 * (w_new - w_old)
    print(f"\nsummation wall: rho_w {first['rho'][0]:.6f} -> {second['rho'][0]:.6f} kg/m^3")
    assert second["rho"][0] == pytest.approx(rho_w, rel=1e-12)
    assert second["p"][0] == pytest.approx(tait_pressure(rho_w, RHO0, C, GAMMA, P_BACK), rel=1e-12)
    assert second["vol"][0] == pytest.approx(1.1e-4 / rho_w, rel=1e-12)
    assert WALL_PRESSURES[SUMMATION] == "summation"


def test_a_summation_wall_beside_a_buffer_keeps_eq27():
    """A wall with a buffer particle in its support at the first pass keeps the extrapolated
    pressure after its neighbours move (a buffer's rows, refilled a spacing at a time, would
    hold its kernel sum in a sawtooth); the same wall beside fluid only follows Eq. 6."""
    x, y, p, rho = _scene()
    kind = np.array([WALL_NO_SLIP, BUFFER_KIND, FLUID, FLUID, FLUID], dtype=np.int8)
    y2 = y.copy()
    y2[1] = 0.4 * H  # the buffer particle approaches the wall
    y2[2] = 0.9 * H  # and so does a fluid particle
    fill = np.full(len(x), math.nan)
    _wall_pass(x, y, p, rho, "summation", fill, kind)
    assert fill[0] == FILL_EXTRAPOLATED
    moved = _wall_pass(x, y2, p, rho, "summation", fill, kind)
    extrapolated = _wall_pass(x, y2, p, rho, "extrapolated", np.zeros(0), kind)
    fluid_only = np.full(len(x), math.nan)
    _wall_pass(x, y, p, rho, "summation", fluid_only)
    followed = _wall_pass(x, y2, p, rho, "summation", fluid_only)
    print(
        f"\nwall beside a buffer p_w {moved['p'][0]:.6f} Pa (Eq. 27 {extrapolated['p'][0]:.6f});"
        f" beside fluid only {followed['p'][0]:.6f} Pa"
    )
    for field in ("p", "rho", "vol"):
        assert moved[field][0] == extrapolated[field][0]
    assert followed["p"][0] != pytest.approx(extrapolated["p"][0], rel=1e-3)


def test_only_the_summation_wall_has_the_fill_field():
    assert [f.name for f in AdamiWalls().fields()] == ["u_wall", "v_wall"]
    fill = AdamiWalls("summation").fields()[-1]
    assert fill.name == "wall_fill" and fill.state and math.isnan(fill.fill)


@pytest.mark.parametrize(
    ("densities", "present", "chosen", "expected"),
    [
        ((1000.0, 1.2), None, "auto", "summation"),  # liquid and gas: a gas layer can form
        ((1000.0, 1.2), {0}, "auto", "extrapolated"),  # only the liquid in the scene
        ((1000.0,), None, "auto", "extrapolated"),  # one phase
        ((1000.0, 1000.0), None, "auto", "extrapolated"),  # two of like density
        ((1000.0, 101.0), None, "auto", "extrapolated"),  # just under a ratio of 10
        ((1000.0, 100.0), None, "auto", "summation"),  # at it
        ((1000.0, 1.2), None, "extrapolated", "extrapolated"),  # a choice is kept
        ((1000.0,), None, "summation", "summation"),
    ],
)
def test_auto_wall_pressure_follows_the_density_ratio(densities, present, chosen, expected):
    """physics.wall_pressure 'auto' is the summation wall where the phases present span a
    density ratio of SUMMATION_WALL_RATIO or more, the extrapolated one otherwise; any other
    value is taken as given."""
    from jetsph.scenes.base import SUMMATION_WALL_RATIO, wall_pressure

    assert SUMMATION_WALL_RATIO == 10.0
    config = {
        "phases": [{"name": f"p{i}", "density": rho} for i, rho in enumerate(densities)],
        "physics": {"wall_pressure": chosen},
    }
    assert wall_pressure(config, present) == expected
