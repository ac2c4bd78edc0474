"""The halo copies reach every particle an open boundary's ghost point reads.

A buffer particle's fields come from the fluid within a support of its ghost point, the
particle mirrored into the fluid (kernels/open_boundaries.py), which can lie farther than
a support from the particle's rank. The halo copies the particles of the zones the ghost
points read (open_boundaries.ghost_halo) at the longer reach and the rest a support deep.
Checked on the scenes' own particles against brute force, for many decompositions: every
cut of 2 to 9 slab or RCB boxes over weighted particle sets, which puts cuts at all
distances from the lines. (The MPI runs of tests/test_mpi.py agree bitwise, but their few
cuts lie too far from the lines to need the longer reach.)
"""

import numpy as np
import pytest

from jetsph.config import load_config
from jetsph.kernels.quintic import SUPPORT_RADIUS
from jetsph.open_boundaries import ghost_halo
from jetsph.parallel.decomposition import bisect
from jetsph.particles import buffer_mask, fluid_mask
from jetsph.scenes import SCENES, builtin_config, scene_schemas

OPEN = ("open_channel", "atomizer")


def scene(name: str):
    config = load_config(builtin_config(name), scene_schemas())
    if name == "open_channel":
        config["scene"]["particles_across"] = 12
    setup = SCENES[name].build(config)
    p = setup.particles
    return setup, p["x"], p["y"], p["kind"], p["buffer"]


def ghost_reads(setup, x, y, kind, buffer, support):
    """(b, q) index pairs: buffer particle b's ghost point reads fluid-state particle q."""
    from jetsph.models import OpenBoundary

    lines = {m.index: m for m in setup.models if isinstance(m, OpenBoundary)}
    readers = np.flatnonzero(buffer_mask(kind))
    readable = np.flatnonzero(fluid_mask(kind) & ~buffer_mask(kind))
    pairs = []
    for b in readers:
        m = lines[int(buffer[b])]
        nx, ny = m.normal
        depth = (m.origin[0] - x[b]) * nx + (m.origin[1] - y[b]) * ny
        gx, gy = x[b] + 2.0 * depth * nx, y[b] + 2.0 * depth * ny
        near = readable[np.hypot(x[readable] - gx, y[readable] - gy) < support]
        pairs.extend((b, q) for q in near)
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


def missing_copies(setup, x, y, kind, buffer, deep, decompositions, support):
    """Per decomposition, the ghost reads whose particle is neither on the buffer particle's
    rank nor copied to it; and the copies in all."""
    pairs = ghost_reads(setup, x, y, kind, buffer, support)
    missing, copies = [], 0
    for d in decompositions:
        owner = d.owner_of(x, y)
        on_rank = [set(np.flatnonzero(owner == r)) for r in range(d.size)]
        for s in range(d.size):
            others = [r for r in range(d.size) if r != s]
            sent = d.halo_sends(s, others, x, y, owner == s, support, deep)
            for r, idx in sent.items():
                on_rank[r].update(idx.tolist())
                copies += idx.size
        lost = sum(int(q not in on_rank[owner[b]]) for b, q in pairs)
        missing.append(lost)
    return missing, copies, len(pairs)


def decompositions(setup, x, y, seed=0):
    """Slabs and RCB of 2-9 boxes on the particles weighted at random (cuts anywhere), and
    two boxes cut parallel to each open line at 0 to 4 whole spacings either side of it (a cut
    by count falls at the median of the particles of a band centred there, and RCB cuts
    the band across its longer side)."""
    from jetsph.models import OpenBoundary

    rng = np.random.default_rng(seed)
    bounds = ((x.min(), x.max() + 1e-12), (y.min(), y.max() + 1e-12))
    out = []
    for ranks in range(2, 10):
        for method in ("slabs", "rcb"):
            keep = rng.random(x.size) < rng.uniform(0.2, 1.0, size=x.size)
            out.append(bisect(x[keep], y[keep], ranks, bounds, (0.0, 0.0), method=method))
    for m in (m for m in setup.models if isinstance(m, OpenBoundary)):
        axis = int(abs(m.normal[1]) > abs(m.normal[0]))  # the lines are along x or y
        across, along = (x, y) if axis == 0 else (y, x)
        mid = m.origin[1 - axis] + 0.5 * m.width * m.tangent[1 - axis]
        for offset in np.arange(-4.0, 4.5, 1.0) * setup.dx:
            c = m.origin[axis] + offset
            band = (np.abs(across - c) < 10 * setup.dx) & (np.abs(along - mid) < 2 * setup.dx)
            lo = [x[band].min(), y[band].min()]
            hi = [x[band].max() + 1e-12, y[band].max() + 1e-12]
            box = ((lo[0], hi[0]), (lo[1], hi[1]))
            out.append(bisect(x[band], y[band], 2, box, (0.0, 0.0), method="rcb"))
    return out


@pytest.mark.parametrize("name", OPEN)
def test_every_particle_a_ghost_point_reads_is_on_the_readers_rank(name):
    setup, x, y, kind, buffer = scene(name)
    support = SUPPORT_RADIUS * setup.dx
    deep = ghost_halo(setup.models, support)
    cuts = decompositions(setup, x, y)
    missing, copies, reads = missing_copies(setup, x, y, kind, buffer, deep, cuts, support)
    # The same decompositions with the halo one support deep everywhere: reads are lost
    # (the test can fail), and with the deep reach everywhere (the old halo) the copies.
    shallow, shallow_copies, _ = missing_copies(setup, x, y, kind, buffer, None, cuts, support)
    _, deep_copies, _ = missing_copies(setup, x, y, kind, buffer, None, cuts, deep.reach)
    print(
        f"{name}: {reads} ghost reads, {len(cuts)} decompositions; reads missed: "
        f"{sum(missing)} (a support everywhere: {sum(shallow)}); copies: {copies} "
        f"(a support: {shallow_copies}, {deep.reach / setup.dx:.0f} spacings everywhere: "
        f"{deep_copies})"
    )
    assert sum(missing) == 0
    assert sum(shallow) > 0
    assert shallow_copies <= copies < deep_copies
