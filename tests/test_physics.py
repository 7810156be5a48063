"""Whole-engine physics checks (model.md sec. 2-7), sized for a 2-core CPU."""

import math

import numpy as np
import pytest

import warpsph as ws
from warpsph import heightfield
from warpsph.scene import SceneBuilder, cap_radius, lattice_domain, water_parameters

from conftest import lattice_ball, lattice_box

DX = 1.0e-4


def water(mu=1.0e-3):
    return ws.FluidType("water", density=1000.0, viscosity=mu)


def test_momentum_conserved_free_blob(device):
    """Fluid-fluid pair terms are antisymmetric: total momentum of a free blob stays put."""
    x = lattice_ball(4.5 * DX, DX)
    rng = np.random.default_rng(1)
    v = rng.normal(scale=0.05, size=x.shape) + np.array([0.1, -0.05, 0.02])
    s = 2e-7
    p = ws.Parameters(dx=DX, h=3 * DX, sound_speed=100.0, types=(water(),), interaction=((s,),), gravity=(0, 0, 0))
    p = p.replace(sound_speed=max(p.min_sound_speed(), 5.0), ramp_steps=50)
    ps = ws.ParticleSet()
    ps.add(x, type=0, velocities=v)
    sim = ws.Simulation(p, ps, device=device)
    d0 = sim.diagnostics()
    scale = float(np.sum(p.type_mass(0) * np.linalg.norm(v, axis=1)))
    sim.run(steps=500)
    d1 = sim.diagnostics()
    drift = np.abs(d1.momentum - d0.momentum).max()
    assert drift < 1e-5 * scale, (d0.momentum, d1.momentum, scale)
    # the forces did act: the velocities changed far beyond round-off
    assert abs(d1.kinetic_energy - d0.kinetic_energy) > 1e-3 * d0.kinetic_energy


def test_per_type_gravity_accelerates_each_blob_by_its_own_g(device):
    """Two non-interacting blobs of two fluid types with their own g: each centre of mass moves
    as g_k t (internal forces cancel pairwise), the batched-ensemble use of FluidType.gravity."""
    x = lattice_ball(3.5 * DX, DX)
    ga, gb = (2.0, 0.0, -1.0), (0.0, -3.0, 0.5)
    s = 2e-7
    types = (ws.FluidType("a", gravity=ga), ws.FluidType("b", gravity=gb))
    p = ws.Parameters(dx=DX, h=3 * DX, sound_speed=100.0, types=types, interaction=((s, 0.0), (0.0, s)), gravity=(0, 0, -9.81))
    p = p.replace(sound_speed=max(p.min_sound_speed(), 5.0), ramp_steps=20)
    ps = ws.ParticleSet()
    ps.add(x, type=0)
    ps.add(x + np.array([30 * DX, 0.0, 0.0]), type=1)
    sim = ws.Simulation(p, ps, device=device)
    sim.run(steps=200)
    snap = sim.snapshot()
    t = snap.time
    assert t > 0.0
    # the lattice balls shed a few fast particles; the blobs must still be out of each other's reach
    xa, xb = snap.positions[snap.types == 0], snap.positions[snap.types == 1]
    assert xb[:, 0].min() - xa[:, 0].max() > p.h
    for k, g in enumerate((ga, gb)):
        u = snap.velocities[snap.types == k].mean(axis=0)
        np.testing.assert_allclose(u, np.array(g) * t, atol=1e-4 * 3.0 * t)


def test_free_droplet_relaxes_to_sphere(device):
    """g = 0: a lattice-cut ball relaxes toward a sphere and stays bounded (no particle flung out)."""
    R = 6 * DX
    x = lattice_ball(R, DX)
    s = 5e-7
    p = ws.Parameters(dx=DX, h=3 * DX, sound_speed=100.0, types=(water(),), interaction=((s,),), gravity=(0, 0, 0))
    p = p.replace(sound_speed=p.min_sound_speed(), relax_steps=300, ramp_steps=200)
    ps = ws.ParticleSet()
    ps.add(x, type=0)
    sim = ws.Simulation(p, ps, device=device)
    sim.run(steps=1000)
    snap = sim.snapshot()
    r = snap.positions - snap.positions.mean(axis=0)
    dist = np.linalg.norm(r, axis=1)
    assert dist.max() < 1.15 * R
    # principal second moments nearly equal (a sphere), ratio of extremes within 10 %
    ev = np.linalg.eigvalsh(r.T @ r / len(r))
    assert ev.max() / ev.min() < 1.10
    d = sim.diagnostics()
    assert 990.0 < d.density_max < 1100.0
    assert d.max_speed < 0.1 * p.sound_speed


def _wall(nx, ny, layers, z_top):
    """Solid lattice layers below z_top (the first layer half a spacing below it)."""
    return lattice_box(nx, ny, layers, DX, origin=(0.0, 0.0, z_top - layers * DX))


def test_hydrostatic_pool(device):
    """A pool at rest on a wall: P rises by rho g d over a depth d (fitted dP/dz = -rho g within 5 %),
    the profile is linear, and no particle goes below the wall."""
    nx = ny = 9
    depth = 20
    g = 9.81
    fluid = lattice_box(nx, ny, depth, DX)
    wall = _wall(nx, ny, 4, 0.0)
    mu = 0.05
    p = ws.Parameters(
        dx=DX, h=3 * DX, sound_speed=2.0, types=(water(mu), ws.SolidType()),
        interaction=((0.0, 0.0), (0.0, 0.0)), gravity=(0.0, 0.0, -g),
        domain=ws.Domain((0.0, 0.0, -4 * DX), (nx * DX, ny * DX, 30 * DX), (True, True, False)),
    )
    ps = ws.ParticleSet()
    ps.add(fluid, type=0)
    ps.add(wall, type=1)
    sim = ws.Simulation(p, ps, device=device)
    sim.run(t_end=0.06)
    acc = []
    for _ in range(20):
        sim.run(steps=25)
        sn = sim.snapshot()
        acc.append(sn)
    fl = acc[-1].types == 0
    assert acc[-1].positions[fl, 2].min() > 0.0
    z = np.concatenate([a.positions[a.types == 0, 2] for a in acc])
    P = np.concatenate([a.pressure[a.types == 0] for a in acc])
    # bulk only: more than h from the wall and from the free surface
    top = np.percentile(z, 99)
    sel = (z > 4 * DX) & (z < top - 4 * DX)
    slope = np.polyfit(z[sel], P[sel], 1)[0]
    rho = 1000.0
    assert slope == pytest.approx(-rho * g, rel=0.05)
    # the bulk profile is hydrostatic (linear in depth), not just on average
    resid = P[sel] - np.polyval(np.polyfit(z[sel], P[sel], 1), z[sel])
    depth = z[sel].max() - z[sel].min()
    assert np.sqrt(np.mean(resid**2)) < 0.2 * rho * g * depth


def test_poiseuille_flow(device):
    """Gravity-driven flow between two periodic walls reaches the Poiseuille profile within 3 %.

    Solid neighbours enter with v_j = 0 (model.md sec. 4), which puts the no-slip plane on the
    first layer of wall particles, half a spacing outside the fluid lattice: the analytic
    profile is u(z) = g (z - z_b) (z_t - z) / (2 nu) with z_b, z_t those layers (W_eff = W + dx).
    Measured on CPU: max error 1.5 % of u_max (and 19 % against the midpoint walls).
    """
    nx = ny = 9
    nz = 12
    W = nz * DX
    g = 1.0e-3
    mu = 1.0e-3
    nu = mu / 1000.0
    fluid = lattice_box(nx, ny, nz, DX)
    bottom = _wall(nx, ny, 4, 0.0)
    top = lattice_box(nx, ny, 4, DX, origin=(0.0, 0.0, W))
    W_eff = W + DX
    u_max = g * W_eff * W_eff / (8 * nu)
    p = ws.Parameters(
        dx=DX, h=3 * DX, sound_speed=0.02, types=(water(mu), ws.SolidType()),
        interaction=((0.0, 0.0), (0.0, 0.0)), gravity=(g, 0.0, 0.0), max_speed_hint=u_max,
        domain=ws.Domain((0.0, 0.0, -4 * DX), (nx * DX, ny * DX, W + 4 * DX), (True, True, False)),
    )
    ps = ws.ParticleSet()
    ps.add(fluid, type=0)
    ps.add(bottom, type=1)
    ps.add(top, type=1)
    sim = ws.Simulation(p, ps, device=device)
    sim.run(t_end=1.0)
    sn = sim.snapshot()
    fl = sn.types == 0
    z = sn.positions[fl, 2]
    u = sn.velocities[fl, 0]
    layer = np.clip(np.floor(z / DX).astype(int), 0, nz - 1)
    zc = (np.arange(nz) + 0.5) * DX
    u_sim = np.array([u[layer == k].mean() for k in range(nz)])
    u_an = g * (zc + 0.5 * DX) * (W + 0.5 * DX - zc) / (2 * nu)
    err = np.abs(u_sim - u_an).max() / u_max
    assert err < 0.03, (u_sim / u_max, u_an / u_max)
    # a velocity-free check would pass with the physics off: make sure the flow developed
    assert u_sim.max() > 0.9 * u_max


def test_film_at_rest_on_wall_stays_calm(device):
    """A wetting film on a flat wall, after relaxation, stays at rest and out of the wall.

    Own-summation wall pressure (what the scene builders use). Under the mirrored option the
    same film ran away (0.06 -> 5.8 m/s within 1000 steps, fluid sinking into the wall), which
    is why this test pins the choice.
    """
    nx = ny = 12
    s = 5e-7
    fluid = lattice_box(nx, ny, 6, DX)
    wall = _wall(nx, ny, 4, 0.0)
    p = ws.Parameters(
        dx=DX, h=3 * DX, sound_speed=100.0, types=(water(), ws.SolidType()),
        interaction=((s, s), (s, 0.0)), gravity=(0.0, 0.0, 0.0),
        domain=ws.Domain((0.0, 0.0, -4 * DX), (nx * DX, ny * DX, 20 * DX), (True, True, False)),
        wall_pressure="summation", relax_steps=1500, relax_damping=0.02,
    )
    p = p.replace(sound_speed=p.min_sound_speed())
    ps = ws.ParticleSet()
    ps.add(fluid, type=0)
    ps.add(wall, type=1)
    sim = ws.Simulation(p, ps, device=device)
    sim.run(steps=1500)
    vmax = []
    for _ in range(12):
        sim.run(steps=100)
        vmax.append(sim.diagnostics().max_speed)
    sn = sim.snapshot()
    z = sn.positions[sn.types == 0, 2]
    assert max(vmax) < 0.15, vmax
    assert z.min() > 0.0
    assert 995.0 < sim.diagnostics().density_min


@pytest.mark.parametrize("skin", [0.0, 0.15])
def test_restore_continues_bit_for_bit(device, skin):
    """2N steps in two frames == N steps + snapshot (device order) + restore + N steps, exactly.

    With a Verlet skin the list is rebuilt at every frame boundary, which is what makes it exact.
    """
    x = lattice_ball(4.5 * DX, DX)
    p = ws.Parameters(dx=DX, h=3 * DX, sound_speed=100.0, types=(water(),), interaction=((5e-7,),),
                      gravity=(0, 0, -9.81), ramp_steps=20, reorder_interval=7, neighbour_skin=skin)
    p = p.replace(sound_speed=p.min_sound_speed())
    ps = ws.ParticleSet()
    ps.add(x, type=0)
    ref = ws.Simulation(p, ps, device=device)
    ref.run(steps=60, frames=2, callback=lambda sim, k: None)
    a = ws.Simulation(p, ps, device=device)
    a.run(steps=30)
    b = ws.Simulation(p, ps, device=device)
    b.restore(a.snapshot(order="device"))
    b.run(steps=30)
    r, s = ref.snapshot(), b.snapshot()
    np.testing.assert_array_equal(r.positions, s.positions)
    np.testing.assert_array_equal(r.velocities, s.velocities)
    assert r.time == s.time and r.step == s.step
    # and the run did move
    assert np.abs(r.velocities).max() > 1e-3


def _falling_blob(radius: float, relax_steps: int):
    """A lattice ball of water (h = 3 dx, s = 5e-7 N) under gravity, and its parameters."""
    p = ws.Parameters(dx=DX, h=3 * DX, sound_speed=100.0, types=(water(),), interaction=((5e-7,),),
                      gravity=(0, 0, -9.81), ramp_steps=20, relax_steps=relax_steps)
    ps = ws.ParticleSet()
    ps.add(lattice_ball(radius, DX), type=0)
    return p.replace(sound_speed=p.min_sound_speed()), ps


def test_verlet_skin_gives_the_same_dynamics(device):
    """A skin only changes when the list is rebuilt: 100 steps agree with skin 0 to round-off."""
    p, ps = _falling_blob(5 * DX, relax_steps=30)
    out = []
    for skin in (0.0, 0.2):
        sim = ws.Simulation(p.replace(neighbour_skin=skin), ps, device=device)
        sim.run(steps=100)
        out.append(sim.snapshot())
    a, b = out
    assert np.abs(a.positions - b.positions).max() < 1e-5 * 5 * DX
    assert np.abs(a.velocities - b.velocities).max() < 1e-4 * np.abs(a.velocities).max()


@pytest.mark.parametrize("capacity", [0, 112])
def test_list_overflow_falls_back_to_the_grid(device, capacity):
    """Particles with more neighbours than list slots scan the grid instead (capacity 0: all of
    them; 112 slots: the dense interior overflows, the surface does not): 50 steps agree with the
    default list to round-off."""
    p, ps = _falling_blob(4.5 * DX, relax_steps=20)
    out = []
    for cap in (None, capacity):
        sim = ws.Simulation(p.replace(neighbour_capacity=cap), ps, device=device)
        sim.run(steps=50)
        out.append(sim.snapshot())
        counts = sim.solver.neighbour_count.numpy()
        slots = 4 * sim.solver.neighbours.shape[0]
        if cap is None:
            assert counts.max() <= slots
        elif cap > 0:
            assert (counts > slots).any() and (counts <= slots).any(), (counts.min(), counts.max(), slots)
    a, b = out
    assert np.abs(a.number_density - b.number_density).max() < 1e-5 * a.number_density.max()
    assert np.abs(a.velocities - b.velocities).max() < 1e-4 * np.abs(a.velocities).max()


def test_wall_repulsion_keeps_a_wetting_droplet_out_of_the_wall(device):
    """A spread, wetting droplet (30 deg cap, s_fs/s_ff = 0.93) at h = 4 dx after its relaxation.

    As written (wall_repulsion = 0) fluid seeps through the gaps of the wall lattice (measured: 65
    of 300 particles below the wall surface, down to the wall's bottom layer); with the
    short-range repulsion (k = 0.01, the scene builders' setting) none is below it.
    """
    dx, theta, vol = 1e-4, 30.0, 0.3
    h = 4 * dx
    foot = cap_radius(vol * 1e-9, theta) * math.sin(math.radians(theta))
    L = 2 * foot + 6 * h
    dom = lattice_domain(dx, (0.0, 0.0, -2 * h - 2 * dx), (L, L, 12 * h), periodic=(True, True, False))
    below = {}
    for k in (0.0, 0.01):
        p = water_parameters(dx, h_over_dx=4.0, contact_angles=theta, gravity=0.0, domain=dom, wall_repulsion=k)
        b = SceneBuilder(p)
        nx, ny, _ = b.shape
        b.add_wall(heightfield.flat(nx, ny, dx, periodic=True))
        b.add_droplet(x=0.5 * L, y=0.5 * L, volume_ul=vol, contact_angle=theta)
        sc = b.build("seep", t_end=1.0)
        sim = ws.Simulation(sc.params, sc.particles, device=device)
        sim.run(steps=sc.params.relax_steps)
        sn = sim.snapshot()
        z = sn.positions[sn.types == 0, 2]  # the wall surface is z = 0
        below[k] = int((z < 0.0).sum())
        if k > 0.0:
            assert z.min() > 0.0, z.min() / dx
    assert below[0.0] > 10 and below[0.01] == 0, below


def test_anneal_noise_has_the_ornstein_uhlenbeck_variance(device):
    """Isolated fluid particles (2 h apart: no pair, pressure or viscous force) under the anneal:
    each velocity component follows var_k = (1 - a)^2 var_(k-1) + a (2 - a) u_k^2 on the annealed
    steps k = relax - anneal ... relax - 1, u_k = u0 sqrt((relax - k) / anneal), independently per
    component; the noise is keyed by particle id (the same velocities whether the solver sorts
    its particles every step or never), the seed changes it, and the relaxation's last step
    leaves v = 0."""
    h = 3 * DX
    g = np.arange(32) * 2.0 * h
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    relax, anneal, u0, a = 120, 100, 0.5, 0.2  # a(2 - a) = 0.36 against 2a = 0.4: a wrong factor shows
    p = ws.Parameters(dx=DX, h=h, sound_speed=20.0, types=(water(),), interaction=((2e-7,),), gravity=(0, 0, 0),
                      relax_steps=relax, anneal_steps=anneal, anneal_speed=u0, relax_damping=a, anneal_seed=7)

    def run(steps, **changes):
        ps = ws.ParticleSet()
        ps.add(x, type=0)
        sim = ws.Simulation(p.replace(**changes), ps, device=device)
        sim.run(steps=steps)
        return sim.snapshot().velocities

    def expected(k_stop):
        var = 0.0
        for k in range(1, k_stop + 1):  # the kick closing step k sees the clock at k
            left = relax - k
            var = var * (1 - a) ** 2 + (a * (2 - a) * u0 * u0 * left / anneal if left <= anneal else 0.0)
        return var

    first = relax - anneal
    assert np.all(run(first - 1) == 0.0)  # damping only before the anneal
    # 3 * 32768 samples: relative standard error of a variance sqrt(2 / 98304) = 0.45 %
    v1 = run(first)
    assert float(np.mean(v1**2)) == pytest.approx(a * (2 - a) * u0 * u0, rel=0.02)
    k_stop = 60
    v = run(k_stop)
    var = expected(k_stop)
    for c in range(3):
        assert float(np.mean(v[:, c] ** 2)) == pytest.approx(var, rel=0.03), (c, var)
    for c, d in ((0, 1), (0, 2), (1, 2)):
        assert abs(float(np.mean(v[:, c] * v[:, d]))) < 0.02 * var
    assert abs(float(np.mean(v))) < 4 * math.sqrt(var / v.size)
    for interval in (0, 1):
        np.testing.assert_allclose(run(k_stop, reorder_interval=interval), v, rtol=0, atol=1e-6 * math.sqrt(var))
    other = run(k_stop, anneal_seed=8)
    assert abs(float(np.mean(other[:, 0] * v[:, 0]))) < 0.02 * var  # another seed: uncorrelated noise
    assert np.all(run(relax) == 0.0)
    # a quench of q damped steps after the anneal: the anneal keeps its steps (relax_steps - q is
    # the old relax_steps), then v falls by (1 - a) per step (no force on isolated particles) to 0
    q = 20
    quenched = dict(relax_steps=relax + q, quench_steps=q)
    last = run(relax - 1, **quenched)
    np.testing.assert_array_equal(last, run(relax - 1))
    np.testing.assert_allclose(run(relax + 9, **quenched), (1 - a) ** 10 * last, rtol=1e-5, atol=1e-9)
    assert np.all(run(relax + q, **quenched) == 0.0)
    # anneal_cool_steps C: u_k = u0 until the last C anneal steps (constant temperature), then cooling
    cool = 30
    var = 0.0
    for k in range(1, k_stop + 1):
        left = relax - k
        var = var * (1 - a) ** 2 + (a * (2 - a) * u0 * u0 * min(1.0, left / cool) if left <= anneal else 0.0)
    held = run(k_stop, anneal_cool_steps=cool)
    assert var > 0.9 * u0 * u0  # near the plateau's u0^2, not the cooling run's
    for c in range(3):
        assert float(np.mean(held[:, c] ** 2)) == pytest.approx(var, rel=0.03), (c, var)


def test_anneal_parameters_are_checked():
    base = dict(dx=DX, h=3 * DX, sound_speed=20.0, types=(water(),), interaction=((2e-7,),), relax_steps=100)
    with pytest.raises(ValueError, match=r"anneal_steps \+ quench_steps = 200 \+ 0 > relax_steps = 100"):
        ws.Parameters(**base, anneal_steps=200, anneal_speed=1.0)
    with pytest.raises(ValueError, match=r"anneal_steps \+ quench_steps = 60 \+ 50 > relax_steps = 100"):
        ws.Parameters(**base, anneal_steps=60, anneal_speed=1.0, quench_steps=50)
    with pytest.raises(ValueError, match="anneal_cool_steps = 60 > anneal_steps = 50"):
        ws.Parameters(**base, anneal_steps=50, anneal_speed=1.0, anneal_cool_steps=60)
    with pytest.raises(ValueError, match="quench_steps = 50 without an anneal"):
        ws.Parameters(**base, quench_steps=50)
    with pytest.raises(ValueError, match="anneal_speed = 0.0"):
        ws.Parameters(**base, anneal_steps=50)
    with pytest.raises(ValueError, match="relax_damping = 0.0"):
        ws.Parameters(**base, anneal_steps=50, anneal_speed=1.0, relax_damping=0.0)
    with pytest.raises(ValueError, match="anneal_speed = nan"):
        ws.Parameters(**base, anneal_steps=50, anneal_speed=float("nan"))


def _wetting_rim(eos_ramp: bool, hdx: float = 5.0, ramp_steps: int = 200):
    """Two fluid layers on a flat wall, as a lattice-cut cap leaves them at its rim: a disc of 12 dx on the
    wall and one of 9 dx on it, whose point (9 dx, 0) has a single in-layer neighbour (a nub, n / n0 about
    0.5), s_fs / s_ff = 1.1, 20 mPa s, wall repulsion k = 0.01, damped relaxation 0.02 per step."""
    L = 2 * 12 + 2 * hdx + 6
    dom = ws.Domain((-L / 2 * DX, -L / 2 * DX, -(hdx + 3) * DX), (L / 2 * DX, L / 2 * DX, 8 * hdx * DX), (True, True, False))
    p = water_parameters(DX, h_over_dx=hdx, contact_angles=90.0, gravity=0.0, domain=dom, wall_repulsion=0.01,
                         fluid=water(0.02))
    s = np.array(p.interaction)
    s[0, 1] = s[1, 0] = 1.1 * s[0, 0]
    p = p.replace(interaction=tuple(map(tuple, s)), relax_steps=1500, relax_damping=0.02, ramp_steps=ramp_steps,
                  eos_ramp=eos_ramp)
    n = int(L)
    g = (np.arange(n) - n // 2) * DX
    X, Y = (a.ravel() for a in np.meshgrid(g, g, indexing="ij"))
    r = np.hypot(X, Y) / DX
    fluid = np.vstack([np.c_[X[r < R + 0.01], Y[r < R + 0.01], np.full((r < R + 0.01).sum(), z * DX)]
                       for R, z in ((12, 0.5), (9, 1.5))])
    wall = np.vstack([np.c_[X, Y, np.full(X.size, -(k + 0.5) * DX)] for k in range(int(math.ceil(hdx)) + 1)])
    ps = ws.ParticleSet()
    ps.add(fluid, type=0)
    ps.add(wall, type=1)
    return p, ps


def test_eos_ramp_keeps_a_lattice_cut_rim_on_a_wetting_wall(device):
    """model.md sec. 5: the s ramp alone is not enough, since the EOS pulls a lattice-cut surface particle in at
    full strength at once. On a wetting wall at h = 5 dx that start blows up in the first tens of steps (the
    failure of the h = 5 dx sessile run of session 24: a rim particle at 0.8 c in 5 steps, thrown about by the
    wall repulsion at 3 c, out of the box); with the EOS ramped with s every particle stays under 0.3 c through
    the ramp and 100 steps beyond it (measured on the CPU: 0.22 c)."""
    p, ps = _wetting_rim(eos_ramp=False)
    with pytest.raises(ws.SimulationError, match=r"blow-up .* Parameters\(eos_ramp=True\)"):
        ws.Simulation(p, ps, device=device).run(steps=60)
    p, ps = _wetting_rim(eos_ramp=True)
    sim = ws.Simulation(p, ps, device=device)
    top = 0.0
    for _ in range(30):
        sim.run(steps=10)
        sn = sim.snapshot()
        top = max(top, float(np.linalg.norm(sn.velocities[sn.types == 0], axis=1).max()))
    assert top < 0.3 * p.sound_speed, top / p.sound_speed


def test_eos_ramp_scales_the_pressure_force_by_the_s_ramp(device):
    """With eos_ramp the force pass's pressure term at step k is r_k = 0.5 (1 - cos(pi k / ramp_steps)) times the
    unramped one of the same state (0 at step 0); the pairwise and repulsion terms and the reported P are
    unchanged."""
    terms = {}
    ramped = ws.Simulation(*_wetting_rim(eos_ramp=True, ramp_steps=8), device=device)
    plain = ws.Simulation(*_wetting_rim(eos_ramp=False, ramp_steps=8), device=device)
    for k in (0, 3):
        if k:
            ramped.run(steps=k)
            plain.restore(ramped.snapshot())
        sn = ramped.snapshot()
        groups = np.where(sn.types == 0, 0, 1).astype(np.int32)
        terms = {name: s.pair_forces_by_group(groups)[sn.types == 0] for name, s in (("ramped", ramped), ("plain", plain))}
        r = 0.5 * (1.0 - math.cos(math.pi * k / 8))
        np.testing.assert_allclose(terms["ramped"][:, :, 0], r * terms["plain"][:, :, 0], rtol=1e-5,
                                   atol=1e-6 * np.abs(terms["plain"][:, :, 0]).max())
        # pairwise and repulsion alike (the viscous term reads velocities a restore does not carry over)
        np.testing.assert_allclose(terms["ramped"][:, :, 2:], terms["plain"][:, :, 2:], rtol=1e-5,
                                   atol=1e-6 * np.abs(terms["plain"][:, :, 2:]).max())
        np.testing.assert_allclose(sn.pressure, plain.snapshot().pressure, rtol=1e-5)  # float32 summation order
    assert np.abs(terms["plain"][:, :, 0]).max() > 0.0
