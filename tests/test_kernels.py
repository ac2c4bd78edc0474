"""Verification of the quintic spline kernel (paper Eq. 4) and the SPH operators built on it.

Every test prints the error it measured (visible with ``pytest -s``). Lattice results are
quadrature errors of the lattice sums, not round-off: their tolerances are set from the
measured values with a margin and the reason is given next to each assertion.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from jetsph.kernels.forces import ETA_OVER_H, VISCOUS_K_2D
from jetsph.kernels.quintic import NORM_2D, SUPPORT_RADIUS, f_value, w_and_f, w_dq, w_value
from jetsph.scenes import simulation

H_VALUES = (1.0, 0.0137)


def kernel_w(r: np.ndarray, h: float) -> np.ndarray:
    """Kernel value at distances r (any shape), through the numba kernel."""
    inv_h = 1.0 / h
    r = np.asarray(r, dtype=float)
    return np.array([w_value(q, inv_h * inv_h) for q in (r * inv_h).ravel()]).reshape(r.shape)


def kernel_f(r: np.ndarray, h: float) -> np.ndarray:
    """F = (dW/dr) / r at distances r > 0."""
    r = np.asarray(r, dtype=float)
    return np.array([f_value(ri, 1.0 / h) for ri in r.ravel()]).reshape(r.shape)


def dw_dr(r: float, inv_h: float) -> float:
    """dW/dr from the kernel's dW/dq: sigma / h * w_dq(r / h)."""
    return NORM_2D * inv_h**3 * w_dq(r * inv_h)


def kernel_dwdr(r: np.ndarray, h: float) -> np.ndarray:
    """dW/dr at distances r."""
    r = np.asarray(r, dtype=float)
    return np.array([dw_dr(ri, 1.0 / h) for ri in r.ravel()]).reshape(r.shape)


def lattice_offsets(dx: float, h: float, origin=(0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
    """Offsets r_b - r_a of a square lattice of spacing dx from a point at `origin` (in units
    of dx, relative to a lattice node) that lie inside the support; the node at the point
    itself is excluded."""
    n = int(math.ceil(SUPPORT_RADIUS * h / dx)) + 2
    i, j = np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1))
    ox = (i.ravel() - origin[0]) * dx
    oy = (j.ravel() - origin[1]) * dx
    r = np.hypot(ox, oy)
    keep = (r < SUPPORT_RADIUS * h) & (r > 0.0)
    return ox[keep], oy[keep]


# -- the kernel itself ---------------------------------------------------------------------


@pytest.mark.parametrize("h", H_VALUES)
def test_normalisation_over_the_plane(h):
    """2 pi int_0^{3h} W(r) r dr = 1.

    r W(r) is a polynomial of degree 6 on each of [0, h], [h, 2h], [2h, 3h], so 8-point
    Gauss-Legendre per piece is exact: what remains is round-off (~1e-16), far below the
    1e-8 asked for. A composite Simpson rule on a fine grid (aligned with the breakpoints,
    error ~ (dr/h)^4) is an independent cross-check.
    """
    nodes, weights = np.polynomial.legendre.leggauss(8)
    total = 0.0
    for k in range(3):
        a, b = k * h, (k + 1) * h
        r = 0.5 * (b - a) * nodes + 0.5 * (a + b)
        total += 0.5 * (b - a) * np.sum(weights * 2.0 * math.pi * r * kernel_w(r, h))
    r = np.linspace(0.0, 3.0 * h, 3 * 2000 + 1)
    f = 2.0 * math.pi * r * kernel_w(r, h)
    dr = r[1] - r[0]
    simpson = dr / 3.0 * (f[0] + f[-1] + 4.0 * f[1:-1:2].sum() + 2.0 * f[2:-1:2].sum())
    print(f"h = {h}: Gauss |int W - 1| = {abs(total - 1):.2e}, Simpson {abs(simpson - 1):.2e}")
    assert abs(total - 1.0) < 1e-8
    assert abs(simpson - 1.0) < 1e-8


@pytest.mark.parametrize("origin", [(0.0, 0.0), (0.3, 0.7)])
def test_lattice_sum_is_one(origin):
    """sum_b W(r_ab) dx^2 over a square lattice with dx = h (the spacing every scene uses).

    This is a quadrature of int W = 1 whose error is aliasing from the kernel's spectrum at
    the reciprocal lattice vectors (Poisson summation); measured +6.3e-5 centred on a node and
    +2.0e-5 at the offset (0.3, 0.7) dx. The 1e-3 bound asked for leaves a wide margin and
    still catches a wrong normalisation constant (7/(478 pi)) or a wrong piece, which would
    move the sum by O(1e-2) or more.
    """
    h = dx = 0.02
    ox, oy = lattice_offsets(dx, h, origin)
    at_node = origin == (0.0, 0.0)
    total = (
        kernel_w(np.hypot(ox, oy), h).sum() + (kernel_w(np.zeros(1), h)[0] if at_node else 0.0)
    ) * dx**2
    print(f"lattice sum at offset {origin} (dx = h): sum W dx^2 - 1 = {total - 1:+.3e}")
    assert abs(total - 1.0) < 1e-3


@pytest.mark.parametrize("h", H_VALUES)
def test_derivatives_match_finite_differences(h):
    """F r and dw_dr against a centred difference of W in r, for q in (0, 3).

    The step is 1e-4 h, shrunk towards q = 3 as 1e-4 (3 - q) h: W ~ (3 - q)^5 there, and
    the truncation error 2 (step / (3 - q))^2 stays ~2e-8 relative. Round-off is
    eps W / (step W'), at most ~1e-9 over the grid (W'(q) ~ -120 q near 0 with W(0) = 66
    unnormalised). Centred differences straddling q = 1 and 2 are fine: the spline is C^4.
    """
    q = np.linspace(0.0, 3.0, 3001)[1:-1]
    r = q * h
    step = 1e-4 * h * np.minimum(1.0, 3.0 - q)
    fd = (kernel_w(r + step, h) - kernel_w(r - step, h)) / (2.0 * step)
    err_f = np.max(np.abs(kernel_f(r, h) * r - fd) / np.abs(fd))
    err_d = np.max(np.abs(kernel_dwdr(r, h) - fd) / np.abs(fd))
    print(f"h = {h}: max rel err F r vs FD {err_f:.2e}, dw_dr vs FD {err_d:.2e}")
    assert np.all(fd < 0.0)  # W decreases strictly on (0, 3h)
    assert err_f < 1e-6
    assert err_d < 1e-6


def test_compact_support_and_continuity():
    """W and dW/dr vanish at and beyond q = 3; W, dW/dr are continuous at q = 1, 2, 3.

    Continuity is probed one ulp either side of each breakpoint: the change over two ulps is
    |W'| 4e-16 in a smooth function, so any jump above 1e-12 W(0) is a wrong piece.
    """
    h = 0.05
    inv_h = 1.0 / h
    for q in (3.0, 3.0 + 1e-12, 3.5, 10.0):
        assert w_value(q, inv_h**2) == 0.0
        assert w_dq(q) == 0.0
        assert dw_dr(q * h, inv_h) == 0.0
        assert f_value(q * h, inv_h) == 0.0
    w0 = w_value(0.0, inv_h**2)
    dmax = np.max(np.abs(kernel_dwdr(np.linspace(0.0, 3.0 * h, 3001), h)))
    jumps = {}
    for q0 in (1.0, 2.0, 3.0):
        lo, hi = np.nextafter(q0, 0.0), np.nextafter(q0, 4.0)
        jw = abs(w_value(hi, inv_h**2) - w_value(lo, inv_h**2)) / w0
        jd = abs(dw_dr(hi * h, inv_h) - dw_dr(lo * h, inv_h)) / dmax
        jumps[q0] = (jw, jd)
        assert jw < 1e-12, f"W jumps at q = {q0}"
        assert jd < 1e-12, f"dW/dr jumps at q = {q0}"
    # W'(0) = 0 (smooth peak) and the kernel is positive inside its support.
    assert w_dq(0.0) == 0.0
    assert np.all(kernel_w(np.linspace(0.0, 2.999 * h, 1000), h) > 0.0)
    print(
        "relative jumps (W, dW/dr) at q = 1, 2, 3:",
        {k: f"{a:.1e}, {b:.1e}" for k, (a, b) in jumps.items()},
    )


# -- SPH operators on a lattice (dx = h) -----------------------------------------------------


def test_gradient_of_linear_field_on_lattice():
    """Eq. 5a, sum_b V_b (f_b - f_a) grad_a W_ab, and the symmetric form of Eq. 8a,
    sum_b V_b (f_a + f_b) grad_a W_ab, for f = 3 + 2 x - 5 y on a lattice with dx = h.

    On a centro-symmetric lattice both reduce to M c with the moment matrix
    M = -sum_b V_b F_ab r_ab r_ab^T. By symmetry M = lambda I exactly, so:
      * a constant field has gradient 0 and the result is parallel to c, to round-off
        (checked to 1e-12);
      * lambda - 1 is the lattice quadrature error of the first moment, measured 7.95e-4 at
        dx = h and -6.7e-6 at dx = h/2 (1.1e-6 at h/3). A 1e-6 agreement is therefore NOT
        attainable by the unnormalised operator on any practical lattice; the bounds below
        (1e-3 at dx = h, 1e-5 at dx = h/2) are the measured values with ~25 % margin, and
        the fall from h to h/2 shows it is quadrature error rather than a kernel defect.
    """
    h = 0.04
    c = np.array([2.0, -5.0])
    xa = np.array([0.37, -0.81])  # the particle a sits on a lattice node away from 0

    def field(px, py):
        return 3.0 + c[0] * px + c[1] * py

    for ratio, bound in ((1.0, 1e-3), (0.5, 1e-5)):
        dx = ratio * h
        ox, oy = lattice_offsets(dx, h)
        xb, yb = xa[0] + ox, xa[1] + oy
        r = np.hypot(ox, oy)
        Fab = kernel_f(r, h)
        vol = dx * dx
        rab = np.stack([-ox, -oy])  # r_a - r_b
        fa, fb = field(*xa), field(xb, yb)
        grad_diff = np.sum(vol * (fb - fa) * Fab * rab, axis=1)
        grad_sym = np.sum(vol * (fa + fb) * Fab * rab, axis=1)
        grad_const = np.sum(vol * 3.0 * Fab * rab, axis=1)
        lam = -np.sum(vol * Fab * ox * ox)
        for g in (grad_diff, grad_sym):
            # Parallel to c with factor lambda: round-off only.
            assert np.max(np.abs(g - lam * c)) < 1e-12 * np.max(np.abs(c))
        assert np.max(np.abs(grad_const)) < 1e-12 * 3.0 / h
        rel = np.max(np.abs(grad_diff - c)) / np.max(np.abs(c))
        print(
            f"dx = {ratio} h: gradient of linear field rel err {rel:.3e} (lambda - 1 = "
            f"{lam - 1:+.3e}), symmetric form {np.max(np.abs(grad_sym - c)) / 5:.3e}, "
            f"constant field {np.max(np.abs(grad_const)):.1e}"
        )
        assert abs(lam - 1.0) < bound
        assert rel < bound


def morris_laplacian(f, xa, ox, oy, h, dx, eta=0.0):
    """2 sum_b V_b (f_a - f_b) F_ab r^2 / (r^2 + eta^2) (Morris, Fox & Zhu 1997)."""
    r = np.hypot(ox, oy)
    damp = r * r / (r * r + eta * eta)
    fa, fb = f(*xa), f(xa[0] + ox, xa[1] + oy)
    return 2.0 * np.sum(dx * dx * (fa - fb) * kernel_f(r, h) * damp)


def monaghan_laplacian(u, xa, ox, oy, h, dx, eta):
    """The paper's Eq. 8b operator, K sum_b V_b (u_ab . r_ab) / (r^2 + eta^2) F_ab r_ab."""
    r = np.hypot(ox, oy)
    ua = np.array(u(*xa))[:, None]
    ub = np.array(u(xa[0] + ox, xa[1] + oy))
    uab = ua - ub
    rab = np.stack([-ox, -oy])
    dot = np.sum(uab * rab, axis=0)
    return VISCOUS_K_2D * np.sum(dx * dx * dot / (r * r + eta * eta) * kernel_f(r, h) * rab, axis=1)


def test_morris_laplacian_of_parabola():
    """Laplacian of f = y^2 (exactly 2) by the Morris operator on a lattice with dx = h.

    The force pass uses it without eta: the error is the lattice quadrature error of the
    second moment (measured +8e-4, bound 1.5e-3). With a regularisation eta = 0.1 h, as
    Eq. 8b has, r^2 / (r^2 + eta^2) >= 0.99 for r >= dx and the result drops by ~0.6 %
    (measured 1.988): the resolution-independent bias that made us drop eta from it.
    """
    h = dx = 0.03
    xa = (0.5, 0.21)  # the linear part of f about y_a != 0 cancels by lattice symmetry
    ox, oy = lattice_offsets(dx, h)

    def f(px, py):
        return py * py

    lap = morris_laplacian(f, xa, ox, oy, h, dx)
    lap_eta = morris_laplacian(f, xa, ox, oy, h, dx, ETA_OVER_H * h)
    print(f"Morris Laplacian of y^2: {lap:.6f} (eta = 0), {lap_eta:.6f} (eta = 0.1 h); exact 2")
    assert abs(lap - 2.0) < 1.5e-3 * 2.0
    assert 0.003 < (2.0 - lap_eta) / 2.0 < 0.01


def test_eq8b_operator_is_low_on_lattice():
    """Known property, not a bug: the paper's Eq. 8b operator (K = 8) gives the shear
    Laplacian of u = (y^2, 0) (exactly (2, 0), and 2 in the continuum limit) about 17 % low
    on a lattice with dx = h. Its integrand x^2 y^2 / r^2 vanishes on the lattice axes, so
    the 24 neighbours sample it poorly: measured 1.656 (eta = 0.1 h), 1.663 (eta = 0).
    The bounds 1.5 and 1.8 bracket that value; a change of K or of the operator would leave
    the bracket. The y component is zero by symmetry (round-off).
    """
    h = dx = 0.03
    xa = (0.2, -0.4)
    ox, oy = lattice_offsets(dx, h)

    def u(px, py):
        return (py * py, np.zeros_like(np.asarray(px, dtype=float)))

    lap = monaghan_laplacian(u, xa, ox, oy, h, dx, ETA_OVER_H * h)
    lap0 = monaghan_laplacian(u, xa, ox, oy, h, dx, 0.0)
    print(
        f"Eq. 8b shear Laplacian of (y^2, 0): {lap[0]:.4f} (eta = 0.1 h, "
        f"{100 * (lap[0] / 2 - 1):+.1f} %), {lap0[0]:.4f} (eta = 0); exact 2; y: {lap[1]:.1e}"
    )
    assert 1.5 < lap[0] < 1.8
    assert 1.5 < lap0[0] < 1.8
    assert abs(lap[1]) < 1e-10


# -- the compiled force pass implements these operators ------------------------------------


@pytest.mark.parametrize("operator", ["morris", "monaghan"])
def test_force_pass_viscous_term_on_shear_wave(operator, tmp_path):
    """The force pass on the Taylor-Green lattice (24 x 24, dx = h) with u = (sin k y, 0),
    uniform masses (so p is uniform and the pressure term cancels) reproduces the lattice
    operator above: a_x = G sin(k y) with G computed here from the lattice offsets.

    Agreement is to round-off of the pressure term: uniform p ~ 1 Pa summed over 24
    neighbours with |V F r| ~ 0.1/h, times ~1e-16 relative differences in rho, gives
    ~1e-12 of max |a_x| ~ 0.4; the bound is 1e-9. The continuum ratio G / (-nu k^2) is
    printed: Morris ~0.99 (k h = 0.26), Eq. 8b ~0.82 (the 17 % of the test above).
    """
    from jetsph.config import validate_config
    from jetsph.scenes import scene_schemas

    n, nu = 24, 0.01
    raw = {
        "scene": {"type": "taylor_green", "particles_across": n},
        "phases": [{"name": "fluid", "density": 1.0, "viscosity": nu, "sound_speed": 10.0}],
        "physics": {"background_pressure": 1.0, "viscous_operator": operator},
        "time": {"end": 0.01},
        "output": {"directory": str(tmp_path)},
        "run": {"progress_interval": 0},
    }
    sim = simulation(validate_config(raw, scene_schemas()))
    s = sim.store
    dx = h = sim.setup.dx
    k = 2.0 * math.pi  # L = 1
    s["m"][:] = dx * dx  # rho0 = 1 on the lattice volume: uniform density and pressure
    s["u"][:] = np.sin(k * s["y"])
    s["v"][:] = 0.0
    sim.initialise()
    ox, oy = lattice_offsets(dx, h)
    r = np.hypot(ox, oy)
    eta2 = (ETA_OVER_H * h) ** 2
    vol, rho = s["vol"][0], s["rho"][0]  # uniform (checked below)
    one_minus_cos = 1.0 - np.cos(k * oy)
    if operator == "morris":
        G = 2.0 * nu * np.sum(vol * kernel_f(r, h) * one_minus_cos)  # no eta in this form
    else:
        G = (
            VISCOUS_K_2D
            * nu
            * np.sum(vol * one_minus_cos * ox * ox / (r * r + eta2) * kernel_f(r, h))
        )
    # mu_ab = mu (= nu, rho0 = 1) for uniform rho; a = f / rho_a, rho_a = rho0 (1 + 6e-5).
    G /= rho
    expected = G * np.sin(k * s["y"])
    scale = np.max(np.abs(expected))
    err_x = np.max(np.abs(s["ax"] - expected)) / scale
    err_y = np.max(np.abs(s["ay"])) / scale
    print(
        f"{operator}: force pass vs lattice operator rel err {err_x:.2e} (a_y {err_y:.1e}); "
        f"G / (-nu k^2) = {G / (-nu * k * k):.4f}"
    )
    assert np.ptp(s["rho"]) < 1e-12
    assert err_x < 1e-9
    assert err_y < 1e-9
    ratio = G / (-nu * k * k)
    assert (0.95 < ratio < 1.0) if operator == "morris" else (0.78 < ratio < 0.86)


@pytest.mark.parametrize("h", [1.0, 3.7e-5])
def test_w_and_f_equal_w_value_and_f_value(h):
    """The force pass's one evaluation of both gives W and F of the separate functions, on
    [0, 3h] through the pieces' joints and beyond the support (zero): the same expressions,
    so the same numbers outside fast-math kernels."""
    r = h * np.concatenate([np.linspace(0.0, 3.2, 3201), [1.0, 2.0, 3.0, 5e-5, 2e-4]])
    inv_h = 1.0 / h
    got = np.array([w_and_f(x, inv_h, inv_h * inv_h) for x in r])
    w = np.array([w_value(x * inv_h, inv_h * inv_h) for x in r])
    f = np.array([f_value(x, inv_h) for x in r])
    err_w = np.abs(got[:, 0] - w).max() / w.max()
    err_f = np.abs(got[:, 1] - f).max() / np.abs(f).max()
    print(f"h = {h}: W to {err_w:.1e}, F to {err_f:.1e} of their largest")
    assert err_w == 0.0 and err_f == 0.0
    assert np.all(got[r * inv_h >= 3.0] == 0.0) and np.count_nonzero(r * inv_h >= 3.0) > 100


def test_f_is_finite_for_coincident_particles():
    """Two particles at the same point must not make NaN: F(0) is the limit W''(0)/h^2
    (-120 sigma / h^4 unnormalised: d/dq of -5(3-q)^4 + 30(2-q)^4 - 75(1-q)^4 at 0)."""
    h = 0.02
    f0 = f_value(0.0, 1.0 / h)
    limit = NORM_2D / h**4 * (20 * 27 - 120 * 8 + 300)
    print(f"\nF(0) = {f0:.6e}, limit {limit:.6e}")
    assert math.isfinite(f0) and abs(f0 / limit - 1.0) < 2e-8
    assert abs(f_value(1e-6 * h, 1.0 / h) / limit - 1.0) < 2e-8


def test_kernel_cache_is_keyed_on_all_kernel_sources(tmp_path):
    """A change to any kernel source (e.g. one that others inline) moves the numba cache to
    a fresh directory, so no kernel is served stale from disk."""
    import shutil

    import numba

    from jetsph import kernels

    assert numba.config.CACHE_DIR.endswith(kernels.sources_digest())
    copy = tmp_path / "jetsph" / "kernels"
    shutil.copytree(kernels.KERNEL_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(kernels.KERNEL_DIR.parent / "particles.py", copy.parent)
    assert kernels.sources_digest(copy) == kernels.sources_digest()
    quintic = copy / "quintic.py"
    quintic.write_text(quintic.read_text() + "\n# changed\n")
    assert kernels.sources_digest(copy) != kernels.sources_digest()
