"""Calibration tables: JSON round trip, inverse maps, and one tiny real Laplace measurement."""

import dataclasses
import json
import math

import numpy as np
import pytest

from warpsph.checkpoint import CheckpointError
from warpsph.calibration import (
    AnglePoint,
    CalibrationTable,
    LaplacePoint,
    RelaxationSchedule,
    angle_for_ratio,
    lowest_height_and_seepage,
    measure_contact_angles,
    measure_laplace,
    measure_laplace_batch,
    START_SPREAD_TOL,
    UnsettledAngleWarning,
    ratio_bracket_for_angle,
    ratio_for_angle,
    reduced_surface_tension,
    s_ff_for_sigma,
    s_fs_for_angle,
    start_spread,
)
from warpsph.scene import first_guess_contact_angle, water_parameters

from conftest import CPU_KERNELS

DX = 1.0e-4
C = 0.0031  # a made-up sigma coefficient for the synthetic tables


def _laplace_point(s_ff: float, r_over_h: float = 3.0) -> LaplacePoint:
    sh = C * s_ff
    n0h5 = reduced_surface_tension(1.0, dx=DX, h_over_dx=3.0)  # sigma_hat of sigma = 1 N/m
    sigma = sh / n0h5
    R = r_over_h * 3.0 * DX
    return LaplacePoint(s_ff, r_over_h, R, 2 * sigma / R, 0.1, 5e3, -5e3, 5e3, 2 * sigma / R, sigma, sh, C, 3000, 300, R / 2, DX)


def _angle_point(ratio: float, theta: float) -> AnglePoint:
    return AnglePoint(ratio, theta, 0.5, theta + 1.0, 90.0, 10 * DX, 4189, DX)


def _table() -> CalibrationTable:
    opts = water_parameters(DX, h_over_dx=3.0, gravity=0.0).options()
    ratios = [0.1, 0.3, 0.5, 0.7, 0.9]
    return CalibrationTable(
        h_over_dx=3.0,
        options=opts,
        laplace=[_laplace_point(s) for s in (1e-6, 2e-6, 4e-6)],
        angles=[_angle_point(r, first_guess_contact_angle(r)) for r in ratios],
        meta={"device": "cpu", "note": math.nan},
    )


def test_table_json_round_trip(tmp_path):
    t = _table()
    path = t.save(tmp_path / "t.json")
    u = CalibrationTable.load(path)
    assert u.h_over_dx == t.h_over_dx
    assert u.options == t.options
    assert u.options["wall_pressure"] == "summation"  # what the scene builders use
    assert u.laplace == t.laplace
    assert u.angles == t.angles
    assert u.meta["device"] == "cpu"
    assert u.sigma_coefficient == pytest.approx(C, rel=1e-12)
    assert u.sigma_coefficient_scatter == pytest.approx(0.0, abs=1e-15)


def test_ratio_for_angle_inverts_the_table_exactly():
    t = _table()
    for a in t.angles:
        assert ratio_for_angle(t, a.theta) == pytest.approx(a.ratio, abs=1e-12)
        assert angle_for_ratio(t, a.ratio) == pytest.approx(a.theta, abs=1e-12)
    # linear between nodes: halfway in theta between ratios 0.3 and 0.5
    t3, t5 = first_guess_contact_angle(0.3), first_guess_contact_angle(0.5)
    assert ratio_for_angle(t, 0.5 * (t3 + t5)) == pytest.approx(0.4, abs=1e-12)
    assert s_fs_for_angle(t, 90.0, 2e-6) == pytest.approx(1e-6, rel=1e-12)


def test_angle_out_of_range_is_an_error():
    t = _table()
    hi = first_guess_contact_angle(0.1)  # 143.1 degrees
    with pytest.raises(ValueError, match="outside the table's range"):
        ratio_for_angle(t, hi + 1.0)
    with pytest.raises(ValueError, match="outside the table's range"):
        ratio_for_angle(t, 10.0)
    with pytest.raises(ValueError, match="outside the table's range"):
        angle_for_ratio(t, 1.2)


def test_non_monotone_angles_are_pooled():
    t = _table()
    t.angles = [_angle_point(0.1, 140.0), _angle_point(0.3, 100.0), _angle_point(0.5, 104.0), _angle_point(0.7, 60.0)]
    # 100 and 104 violate theta decreasing in ratio; pooled to 102 at both, the tie maps to ratio 0.4
    assert ratio_for_angle(t, 102.0) == pytest.approx(0.4, abs=1e-12)
    assert ratio_for_angle(t, 81.0) == pytest.approx(0.4 + 0.3 * 21.0 / 42.0, abs=1e-12)


def _two_start_table(spread_at_05: float) -> CalibrationTable:
    """Starts 30 degrees below and above each ratio's angle: ending 1 degree apart except at ratio 0.5."""
    t = _table()
    base = {0.3: 120.0, 0.5: 100.0, 0.7: 80.0, 0.9: 60.0}
    t.angles = []
    for r, th in base.items():
        d = spread_at_05 if r == 0.5 else 1.0
        t.angles += [dataclasses.replace(_angle_point(r, th - d / 2), initial_angle=th - 30.0),
                     dataclasses.replace(_angle_point(r, th + d / 2), initial_angle=th + 30.0)]
    return t


def test_ratio_for_angle_warns_where_the_starts_ended_apart():
    t = _two_start_table(12.0)
    assert start_spread(t) == pytest.approx({0.3: 1.0, 0.5: 12.0, 0.7: 1.0, 0.9: 1.0})
    # between 0.7 and 0.9 both ratios are established: the mean curve, no warning
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert ratio_for_angle(t, 70.0) == pytest.approx(0.8, abs=1e-12)
        # low starts 79.5 and 59.5 at 0.7 and 0.9, high 80.5 and 60.5
        assert ratio_bracket_for_angle(t, 70.0) == pytest.approx((0.795, 0.805), abs=1e-12)
    # between 0.3 and 0.5: the mean of 0.5 (100) is no established angle; the answer is still the mean
    # curve's, and the warning names the ratio, its spread and the starts' bracket
    with pytest.warns(UnsettledAngleWarning, match=r"0\.5 \(starts 12\.0 degrees apart\).*0\.375-0\.445"):
        assert ratio_for_angle(t, 110.0) == pytest.approx(0.4, abs=1e-12)
    # low starts: 119.5 at 0.3, 94 at 0.5 -> 110 at 0.3 + 0.2 * 9.5 / 25.5; high starts: 120.5, 106 -> 0.3 + 0.2 * 10.5 / 14.5
    lo, hi = ratio_bracket_for_angle(t, 110.0)
    assert lo == pytest.approx(0.3 + 0.2 * 9.5 / 25.5, abs=1e-12)
    assert hi == pytest.approx(0.3 + 0.2 * 10.5 / 14.5, abs=1e-12)
    # s_fs_for_angle goes through ratio_for_angle, so it warns too
    with pytest.warns(UnsettledAngleWarning):
        s_fs_for_angle(t, 95.0, 1e-6)
    # a spread at the tolerance is accepted
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ratio_for_angle(_two_start_table(START_SPREAD_TOL), 110.0)


def test_s_ff_for_sigma_inverts_and_transfers_across_dx():
    t = _table()
    for p in t.laplace:
        assert s_ff_for_sigma(t, p.sigma, dx=DX) == pytest.approx(p.s_ff, rel=1e-12)
    # the same sigma_hat at half the spacing needs twice the sigma (sigma_hat ~ sigma dx)
    p = t.laplace[1]
    assert s_ff_for_sigma(t, 2.0 * p.sigma, dx=0.5 * DX) == pytest.approx(p.s_ff, rel=1e-9)
    with pytest.raises(ValueError, match="outside the table's range"):
        s_ff_for_sigma(t, 10.0 * t.laplace[-1].sigma, dx=DX)
    with pytest.raises(ValueError, match="outside the table's range"):
        s_ff_for_sigma(t, 0.1 * t.laplace[0].sigma, dx=DX)


def test_options_are_checked():
    t = _table()
    other = water_parameters(DX, h_over_dx=4.0, gravity=0.0)
    with pytest.raises(ValueError, match="other model options"):
        s_ff_for_sigma(t, t.laplace[0].sigma, dx=DX, params=other)
    s_ff_for_sigma(t, t.laplace[0].sigma, dx=DX, params=water_parameters(DX, h_over_dx=3.0, gravity=0.0))


def test_pressure_term_virial_equals_eos_form_on_a_uniform_lattice():
    # sum_j r W'(r) = -3 n on a lattice: the exact virial of the pressure term is (1/V) sum P_i / n_i
    from types import SimpleNamespace

    from warpsph import Domain, Parameters, analysis
    from warpsph.calibration import pressure_term_virial

    dx, h = DX, 3.0 * DX
    L = 12 * dx
    g = (np.arange(12) + 0.5) * dx
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    x = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    p = Parameters(dx=dx, h=h, sound_speed=10.0, domain=Domain((0, 0, 0), (L, L, L), (True, True, True)))
    n = analysis.kernel_number_density(x, h, domain=p.domain)
    P = 1234.0 + 0.0 * n
    snap = SimpleNamespace(positions=x, velocities=0 * x, types=np.zeros(len(x), dtype=np.int32),
                           number_density=n, pressure=P)
    pr = analysis.probe_pressure(snap, p, radius=3 * dx, centre=(L / 2, L / 2, L / 2), include_kinetic=False)
    assert pr.eos == pytest.approx(1234.0, rel=1e-9)
    assert pressure_term_virial(snap, p, pr) == pytest.approx(1234.0, rel=2e-3)


def test_device_pair_virials_equal_the_host_neighbour_sums(device):
    """Simulation.pair_virials (a kernel over the step's own grid and packed data) gives the probe
    the same pairwise and pressure-term virials as the host neighbour search, on a relaxing droplet
    with a wall below it (own-summation wall pressure, as in the scene builders)."""
    from warpsph import Simulation, analysis, heightfield
    from warpsph.calibration import pressure_term_virial
    from warpsph.scene import SceneBuilder, lattice_domain

    dx, h = DX, 3.0 * DX
    L = 24 * dx
    dom = lattice_domain(dx, (0.0, 0.0, -2 * h - 2 * dx), (L, L, 8 * h), periodic=(True, True, False))
    p = water_parameters(dx, h_over_dx=3.0, contact_angles=70.0, gravity=0.0, domain=dom, relax_steps=200, ramp_steps=50)
    b = SceneBuilder(p)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True))
    b.add_droplet(x=0.5 * L, y=0.5 * L, volume_ul=0.3, contact_angle=70.0)
    sc = b.build("virials", t_end=1.0)
    sim = Simulation(sc.params, sc.particles, device=device)
    sim.run(steps=40)  # still in the ramp: the device sums carry it, the host sums get it as a scale
    snap = sim.snapshot()
    pair, press = sim.pair_virials()
    assert pair.shape == press.shape == (len(snap.ids),)
    assert np.all(pair[snap.types != 0] == 0.0)  # solids carry none
    c = analysis.centre_of_mass(snap, p)
    c[2] = 0.5 * h  # the probe reaches into the wall's neighbourhood
    ramp = 0.5 * (1.0 - math.cos(math.pi * 40 / 50))
    host = analysis.probe_pressure(snap, p, radius=2.0 * h, centre=c, interaction_scale=ramp)
    dev = analysis.probe_pressure(snap, p, radius=2.0 * h, centre=c, pair_virials=pair)
    assert host.count == dev.count > 100
    assert dev.pair_virial == pytest.approx(host.pair_virial, rel=1e-4)
    assert pressure_term_virial(snap, p, host, per_particle=press) == pytest.approx(pressure_term_virial(snap, p, host), rel=1e-4)
    with pytest.raises(ValueError, match="pair_virials has shape"):
        analysis.probe_pressure(snap, p, radius=2.0 * h, centre=c, pair_virials=pair[:-1])


@pytest.mark.skipif(not CPU_KERNELS, reason="no CPU kernel compiler on this host")
def test_laplace_measurement_parts_scale_with_s_ff():
    # R = 2 h at h = 3 dx (~900 particles), a short relaxation. Measured (CPU) with this schedule:
    # pair virial -5213 / -10446 Pa, pressure-term virial 5325 / 10363 Pa for s_ff x1 / x2, while
    # their sum (the Laplace pressure, 126 +- 54 and -58 +- 193 Pa) is noise at this size: a
    # droplet this small cannot test the sign of 2 sigma / R (see validation/REPORT.md).
    sch = RelaxationSchedule(relax_steps=400, relax_damping=0.02, ramp_steps=150, measure_steps=100, samples=4)
    p1 = measure_laplace(radius_over_h=2.0, h_over_dx=3.0, s_ff_scale=1.0, schedule=sch, device="cpu")
    p2 = measure_laplace(radius_over_h=2.0, h_over_dx=3.0, s_ff_scale=2.0, schedule=sch, device="cpu")
    # cohesion (pair virial < 0) balanced by the compressed bulk (pressure term > 0) to a few per cent
    assert p1.pair_virial < 0.0 < p1.pressure_virial
    assert abs(p1.pressure) < 0.05 * p1.pressure_virial
    # c ~ sqrt(s_ff) keeps the dimensionless state: both parts double with s_ff
    assert p2.pair_virial / p1.pair_virial == pytest.approx(2.0, rel=0.05)
    assert p2.pressure_virial / p1.pressure_virial == pytest.approx(2.0, rel=0.05)
    assert p2.s_ff == pytest.approx(2.0 * p1.s_ff, rel=1e-12)


@pytest.mark.skipif(not CPU_KERNELS, reason="no CPU kernel compiler on this host")
def test_batched_laplace_droplets_do_not_see_each_other():
    # two equal droplets in one box (4 h apart): the same state to a few per cent, the same count
    sch = RelaxationSchedule(relax_steps=300, relax_damping=0.02, ramp_steps=150, measure_steps=60, samples=3)
    a, b = measure_laplace_batch(radii_over_h=[2.0, 2.0], h_over_dx=3.0, schedule=sch, device="cpu")
    assert a.count == b.count > 500
    assert b.pressure_virial == pytest.approx(a.pressure_virial, rel=0.01)
    assert b.pair_virial == pytest.approx(a.pair_virial, rel=0.01)


@pytest.mark.skipif(not CPU_KERNELS, reason="no CPU kernel compiler on this host")
def test_batched_sessile_droplets_each_wet_their_own_tile():
    # one run, two wall tiles with s_fs/s_ff = 0.2 and 0.8: the non-wetting droplet stands up, the
    # wetting one spreads (both from the same 90-degree start), each keeps its particle count
    sch = RelaxationSchedule(relax_steps=100, relax_damping=0.02, ramp_steps=80, settle_steps=500, measure_steps=60, samples=2)
    lo, hi = measure_contact_angles(ratios=[0.2, 0.8], initial_angles=[90.0, 90.0], h_over_dx=3.0, radius_over_dx=6.0,
                                    schedule=sch, device="cpu")
    n = round(4.0 / 3.0 * math.pi * 6.0**3)
    assert lo.count == hi.count == n
    assert lo.theta > hi.theta + 20.0, (lo.theta, hi.theta)
    assert lo.lowest_height < 2.0 * lo.dx and hi.lowest_height < 2.0 * hi.dx  # both still on their walls
    assert lo.in_wall == hi.in_wall == 0  # the wall repulsion of the scene builders keeps the liquid out


def test_lowest_height_leaves_out_and_counts_liquid_in_the_wall():
    # a droplet hovering 0.6 dx above the plane with two particles seeped 6.9 and 0.1 dx into the
    # wall (as a ratio-0.2 droplet without wall repulsion did on the CPU): its lowest height is the
    # hovering body's, so the lift-off rule still sees it, and the seeped two are counted apart
    dx = 2e-4
    zeta = np.array([0.6, 0.9, 1.4, 3.0, -6.9, -0.1]) * dx
    low, inside = lowest_height_and_seepage(zeta)
    assert low == pytest.approx(0.6 * dx) and inside == 2
    pt = AnglePoint(ratio=0.2, theta=141.0, theta_error=1.0, theta_height_radius=141.0, initial_angle=90.0,
                    equivalent_radius=1.6e-3, count=6, dx=dx, lowest_height=low, in_wall=inside)
    assert pt.lifted_off
    low, inside = lowest_height_and_seepage(np.array([-1.0, -2.0]) * dx)
    assert math.isnan(low) and inside == 2
    assert lowest_height_and_seepage(np.array([0.0, 0.3]) * dx) == (0.0, 0)  # on the plane is not in the wall


@pytest.mark.skipif(not CPU_KERNELS, reason="no CPU kernel compiler on this host")
def test_annealed_sessile_droplet_reaches_one_angle_from_both_sides():
    # s_fs/s_ff = 0.7 (Young-Dupre 66.4 deg), R = 6 dx at h = 3 dx, water, g = 0, started at 36 and
    # 96 deg. Without the anneal the spread start stays spread (R = 8 dx, 12 ms: 36.7 against
    # 65.8 deg, validation/REPORT.md); after 8 ms of anneal (u0 = 3 m/s) both end within 5 degrees of
    # each other (measured 70.6 and 70.0 deg) and near Young-Dupre, with no particle evaporated.
    p = water_parameters(DX, h_over_dx=3.0, gravity=0.0)
    dt = min(p.dt_limit_sound(), p.dt_limit_viscous())
    anneal = round(8e-3 / dt)
    sch = RelaxationSchedule(relax_steps=300 + anneal, relax_damping=0.02, ramp_steps=200, anneal_steps=anneal,
                             anneal_speed=3.0, settle_steps=round(1e-3 / dt), measure_steps=round(0.5e-3 / dt), samples=2)
    lo, hi = measure_contact_angles(ratios=[0.7, 0.7], initial_angles=[36.4, 96.4], h_over_dx=3.0, radius_over_dx=6.0,
                                    schedule=sch, device="cpu")
    assert abs(hi.theta - lo.theta) < 5.0, (lo.theta, hi.theta)
    assert lo.theta == pytest.approx(first_guess_contact_angle(0.7), abs=10.0)
    assert lo.detached == hi.detached == 0


@pytest.mark.skipif(not CPU_KERNELS, reason="no CPU kernel compiler on this host")
def test_sessile_run_resumes_from_its_checkpoint(tmp_path):
    """A sessile run (anneal, traced settling, window) killed after two saves and resumed from its
    checkpoint returns the same angle points and the same trace entries, bit for bit, as the run
    with the same checkpoint settings that was never stopped; a checkpoint of other starts is refused."""
    from warpsph.checkpoint import read_checkpoint
    from warpsph.simulation import Simulation

    sch = RelaxationSchedule(relax_steps=160, relax_damping=0.02, ramp_steps=100, anneal_steps=80, anneal_speed=2.0,
                             settle_steps=120, trace_every=50, measure_steps=40, samples=2)
    kw = dict(ratios=[0.5], initial_angles=[100.0], h_over_dx=3.0, radius_over_dx=5.0, schedule=sch, device="cpu",
              checkpoint_every=70)
    whole_trace: list = []
    (whole,) = measure_contact_angles(checkpoint=tmp_path / "whole.h5", traces=whole_trace, **kw)
    assert [e[0] for e in whole_trace] == [210, 260, 280, 300, 320]  # settling traces, then the two samples
    _, snap = read_checkpoint(tmp_path / "whole.h5")
    assert snap.step == 300  # saved at every stop (70, 140, the relaxation's end 160, 210, 280, 300) but the last
    real_run, calls = Simulation.run, []

    def run_then_die(self, *a, **k):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real_run(self, *a, **k)

    path = tmp_path / "killed.h5"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(Simulation, "run", run_then_die)
        with pytest.raises(KeyboardInterrupt):
            measure_contact_angles(checkpoint=path, traces=[], **kw)
    assert read_checkpoint(path)[1].step == 140  # saved at 70 and 140, killed in the third piece
    trace: list = []
    (resumed,) = measure_contact_angles(checkpoint=path, traces=trace, **kw)
    assert resumed == whole
    assert [(s, t, list(map(list, v))) for s, t, v in trace] == [(s, t, list(map(list, v))) for s, t, v in whole_trace]
    for other in ({"checkpoint_every": 60}, {"schedule": dataclasses.replace(sch, measure_steps=50)}):
        with pytest.raises(CheckpointError, match="holds another run"):
            measure_contact_angles(checkpoint=tmp_path / "whole.h5", **{**kw, **other})
    with pytest.raises(CheckpointError, match="other parameters"):  # other starts: other tiles, another box
        measure_contact_angles(checkpoint=tmp_path / "whole.h5", **{**kw, "initial_angles": [110.0]})


def test_droplets_that_left_the_wall_are_not_in_the_angle_curve():
    # a droplet whose lowest particle is > dx / 2 above the wall has no contact layer: its
    # 'angle' (here 175 deg at ratio 0.1) must not enter theta(ratio) or its inverse
    t = _table()
    in_contact = [dataclasses.replace(a, lowest_height=0.25 * DX) for a in t.angles]
    off = dataclasses.replace(in_contact[0], theta=175.0, lowest_height=3.0 * DX)
    assert off.lifted_off and not in_contact[0].lifted_off
    t.angles = [off] + in_contact[1:]
    with pytest.raises(ValueError, match="outside the table's range"):
        angle_for_ratio(t, 0.1)
    with pytest.raises(ValueError, match="outside the table's range"):
        ratio_for_angle(t, 150.0)
    assert ratio_for_angle(t, first_guess_contact_angle(0.5)) == pytest.approx(0.5, abs=1e-9)


def test_calibrate_anneals_the_laplace_droplets_only_when_asked(monkeypatch):
    import warpsph.calibration as cal

    seen = []

    def fake_batch(*, schedule, **kw):
        seen.append(schedule)
        return []

    monkeypatch.setattr(cal, "measure_laplace_batch", fake_batch)
    sch = RelaxationSchedule(relax_steps=1500, anneal_steps=1000, anneal_speed=2.0, quench_steps=200)
    for flag in (False, True):
        cal.calibrate(h_over_dx=3.0, radii=[3.0], schedule=sch, device="cpu", anneal_laplace=flag)
    plain, annealed = seen
    assert (plain.relax_steps, plain.anneal_steps, plain.anneal_speed, plain.quench_steps) == (300, 0, 0.0, 0)
    assert (annealed.relax_steps, annealed.anneal_steps, annealed.anneal_speed, annealed.quench_steps) == (1500, 1000, 2.0, 200)


def test_calibrate_laplace_noise_takes_the_constant_temperature_test(monkeypatch):
    """laplace_noise > 0 measures the Laplace points at constant noise, after the schedule's damped
    steps only, per s_ff scale; its settings go into the table's meta; it refuses an anneal too."""
    import warpsph.calibration as cal

    calls = []

    def fake_thermal(**kw):
        calls.append(kw)
        return []

    monkeypatch.setattr(cal, "measure_laplace_thermal", fake_thermal)
    monkeypatch.setattr(cal, "measure_laplace_batch", lambda **kw: pytest.fail("the relaxed Laplace test ran"))
    sch = RelaxationSchedule(relax_steps=1500, anneal_steps=1000, anneal_speed=2.0, quench_steps=200, ramp_steps=150,
                             relax_damping=0.03)
    t = cal.calibrate(h_over_dx=3.0, radii=[3.0, 4.0], s_ff_scales=(0.5, 2.0), schedule=sch, device="cpu",
                      laplace_noise=0.02, laplace_equilibrate_steps=700, laplace_window_steps=4000)
    assert [c["s_ff_scale"] for c in calls] == [0.5, 2.0]
    for c in calls:
        assert (c["mach"], c["relax_steps"], c["equilibrate_steps"], c["window_steps"], c["sample_every"], c["block"]) == (
            0.02, 300, 700, 4000, 20, 10)
        assert (c["ramp_steps"], c["relax_damping"]) == (150, 0.03)
        assert c["radii_over_h"] == [3.0, 4.0]
    assert t.meta["laplace_thermal"] == {"mach": 0.02, "relax_steps": 300, "ramp_steps": 150, "relax_damping": 0.03,
                                         "equilibrate_steps": 700, "window_steps": 4000, "sample_every": 20, "block": 10}
    # calibrate's tables merge by their noise speed too (meta["laplace_thermal"]); a noise-free table is u0 = 0
    import dataclasses

    other = dataclasses.replace(t, meta={"laplace_thermal": {**t.meta["laplace_thermal"], "mach": 0.01}})
    with pytest.raises(ValueError, match="noise speeds"):
        CalibrationTable.merge([t, other])
    with pytest.raises(ValueError, match="noise speeds"):
        CalibrationTable.merge([t, dataclasses.replace(t, meta={})])
    assert CalibrationTable.merge([t, dataclasses.replace(t, meta={"thermal": {"mach": 0.02}})]).h_over_dx == 3.0
    with pytest.raises(ValueError, match="exclusive"):
        cal.calibrate(h_over_dx=3.0, radii=[3.0], schedule=sch, device="cpu", anneal_laplace=True, laplace_noise=0.02)
    # liquid columns instead of droplets: the geometry goes to the measurement and into the meta
    calls.clear()
    t = cal.calibrate(h_over_dx=3.0, radii=[12.0, 20.0], schedule=sch, device="cpu", laplace_noise=0.02,
                      laplace_geometry="cylinder")
    assert [c["geometry"] for c in calls] == ["cylinder"]
    assert t.meta["laplace_geometry"] == {"geometry": "cylinder", "column_length_over_h": 4.0}
    with pytest.raises(ValueError, match="laplace_geometry = 'cube'"):
        cal.calibrate(h_over_dx=3.0, radii=[3.0], schedule=sch, device="cpu", laplace_noise=0.02, laplace_geometry="cube")


@pytest.mark.skipif(not CPU_KERNELS, reason="needs Warp's CPU kernels")
def test_thermal_laplace_window_holds_the_noise_temperature():
    """Under measure_laplace_thermal's constant noise the probe's kinetic pressure is rho u0^2
    (equipartition, u0^2 per component: (1 / 3V) sum m |v|^2 = n m u0^2), and the argument checks
    refuse a window too short for two blocks."""
    from warpsph.calibration import measure_laplace_thermal

    mach = 0.03
    (pt,) = measure_laplace_thermal(radii_over_h=[2.5], mach=mach, h_over_dx=3.0, relax_steps=300, equilibrate_steps=300,
                                    window_steps=400, sample_every=20, block=5, device="cpu")
    u0 = mach * water_parameters(1e-4, h_over_dx=3.0, gravity=0.0).sound_speed
    kinetic = pt.pressure - pt.pressure_virial - pt.pair_virial
    assert kinetic == pytest.approx(1000.0 * u0 * u0, rel=0.15)
    assert math.isfinite(pt.pressure_error) and pt.pressure_error > 0.0
    with pytest.raises(ValueError, match="need at least 2 blocks"):
        measure_laplace_thermal(radii_over_h=[2.5], mach=mach, window_steps=100, sample_every=20, block=5)
    with pytest.raises(ValueError, match="mach = 0.0"):
        measure_laplace_thermal(radii_over_h=[2.5], mach=0.0)


@pytest.mark.skipif(not CPU_KERNELS, reason="needs Warp's CPU kernels")
def test_thermal_laplace_resumes_from_its_checkpoint_bit_for_bit(tmp_path):
    """A thermal Laplace run keeps its state and samples in a checkpoint; a second call with the
    file continues from the last save (sample 18 of 20, or step 240 of the relaxation when it was
    killed there) and returns exactly the points of the uninterrupted run. A call with other
    sampling, saves or probe refuses the file."""
    from warpsph.calibration import measure_laplace_thermal

    kw = dict(radii_over_h=[2.5], mach=0.03, h_over_dx=3.0, relax_steps=200, equilibrate_steps=100,
              window_steps=400, sample_every=20, block=5, device="cpu")
    path = tmp_path / "thermal.h5"
    (whole,) = measure_laplace_thermal(checkpoint=path, checkpoint_every=6, **kw)
    from warpsph.checkpoint import read_checkpoint

    _, snap = read_checkpoint(path)
    assert snap.step == 200 + 100 + 18 * 20 and len(snap.extra["metadata"]["laplace_thermal"]["taken"]) == 18
    (resumed,) = measure_laplace_thermal(checkpoint=path, checkpoint_every=6, **kw)
    assert resumed == whole
    # a droplet checkpoint written before the geometry was recorded resumes as a droplet's
    import h5py

    with h5py.File(path, "r+") as f:
        meta = json.loads(f.attrs["metadata"])
        for key in ("geometry", "periodic_length"):
            del meta["laplace_thermal"][key]
        f.attrs["metadata"] = json.dumps(meta)
    (old,) = measure_laplace_thermal(checkpoint=path, checkpoint_every=6, **kw)
    assert old == whole

    # killed in the relaxation after two saves (6 x 20 steps a chunk)
    from warpsph.simulation import Simulation

    real_run, calls = Simulation.run, []

    def run_then_die(self, *a, **k):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real_run(self, *a, **k)

    early = tmp_path / "early.h5"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(Simulation, "run", run_then_die)
        with pytest.raises(KeyboardInterrupt):
            measure_laplace_thermal(checkpoint=early, checkpoint_every=6, **kw)
    assert read_checkpoint(early)[1].step == 240
    (late,) = measure_laplace_thermal(checkpoint=early, checkpoint_every=6, **kw)
    assert late == whole
    for other in ({"sample_every": 10}, {"checkpoint_every": 7}, {"probe_radius_over_h": 0.7}):
        with pytest.raises(CheckpointError, match="holds another run"):
            measure_laplace_thermal(checkpoint=path, **{"checkpoint_every": 6, **kw, **other})


@pytest.mark.skipif(not CPU_KERNELS, reason="needs Warp's CPU kernels")
def test_thermal_laplace_of_a_liquid_column(tmp_path):
    """geometry="cylinder": a column of R = 2.5 h across a periodic y of 4 h, probed by a cylinder.
    Its measured radius is sqrt(N / (pi n L)) (within 3 % of the request), sigma = P R (not P R / 2),
    the probe's kinetic pressure is rho u0^2 as for a droplet, and a resume from its checkpoint
    (the probe's axis goes through the file) returns the same point."""
    from warpsph.calibration import measure_laplace_thermal

    mach = 0.03
    kw = dict(radii_over_h=[2.5], mach=mach, h_over_dx=3.0, relax_steps=200, equilibrate_steps=100, window_steps=400,
              sample_every=20, block=5, device="cpu", geometry="cylinder", column_length_over_h=4.0)
    path = tmp_path / "column.h5"
    (pt,) = measure_laplace_thermal(checkpoint=path, checkpoint_every=6, **kw)
    assert pt.geometry == "cylinder"
    h = 3.0e-4
    assert pt.radius == pytest.approx(2.5 * h, rel=0.03)
    assert pt.count == round(math.pi * 7.5**2) * 12
    assert pt.sigma == pytest.approx(pt.pressure * pt.radius, rel=1e-12)
    u0 = mach * water_parameters(1e-4, h_over_dx=3.0, gravity=0.0).sound_speed
    assert pt.pressure - pt.pressure_virial - pt.pair_virial == pytest.approx(1000.0 * u0 * u0, rel=0.15)
    import h5py

    with h5py.File(path, "r") as f:
        saved = json.loads(f.attrs["metadata"])["laplace_thermal"]
    assert saved["geometry"] == "cylinder" and saved["periodic_length"] == pytest.approx(4.0 * h)
    assert {row[0]["axis"] for row in saved["taken"]} == {1}  # the probes were cylinders along y
    (resumed,) = measure_laplace_thermal(checkpoint=path, checkpoint_every=6, **kw)
    assert resumed == pt
    with pytest.raises(CheckpointError, match="other parameters"):  # a column's file is no droplet's (its box differs)
        measure_laplace_thermal(checkpoint=path, checkpoint_every=6, **{**kw, "geometry": "sphere"})
    with pytest.raises(ValueError, match="breaks up"):
        measure_laplace_thermal(**{**kw, "column_length_over_h": 13.0})
    with pytest.raises(ValueError, match="periodic length must be >= 3 h"):
        measure_laplace_thermal(**{**kw, "column_length_over_h": 2.0})
    with pytest.raises(ValueError, match="geometry = 'cube'"):
        measure_laplace_thermal(**{**kw, "geometry": "cube"})


def test_with_anneal_appends_the_anneal_and_its_quench():
    p = water_parameters(1e-4, h_over_dx=4.0, gravity=0.0)
    base = RelaxationSchedule(relax_steps=300)
    sch = base.with_anneal(p, 2e-3, 0.1, quench_steps=400)
    n = round(2e-3 / p.nominal_dt())
    assert (sch.relax_steps, sch.anneal_steps, sch.quench_steps) == (300 + n + 400, n, 400)
    assert sch.anneal_speed == pytest.approx(0.1 * p.sound_speed)
    assert base.with_anneal(p, 0.0, 0.1) == base
    with pytest.raises(ValueError, match="a quench needs an anneal"):
        base.with_anneal(p, 0.0, 0.1, quench_steps=400)
    with pytest.raises(ValueError, match="a quench needs an anneal"):
        base.with_anneal(p, 1e-9, 0.1, quench_steps=400)  # rounds to 0 anneal steps
    with pytest.raises(ValueError, match="quench_steps = -1"):
        RelaxationSchedule(quench_steps=-1)


def test_parameters_with_anneal_append_it_to_the_relaxation():
    p = water_parameters(1e-4, h_over_dx=3.0, gravity=0.0)
    q = p.with_anneal(1000, 2.0, 500)
    assert (q.relax_steps, q.anneal_steps, q.anneal_speed, q.quench_steps) == (p.relax_steps + 1500, 1000, 2.0, 500)
    with pytest.raises(ValueError, match="quench_steps"):
        p.with_anneal(0, 2.0, 500)  # a quench needs an anneal (Parameters' own check)


def test_merged_constant_temperature_tables_give_s_ff_for_sigma():
    """The measured constant-temperature Laplace tables of s_ff x 0.5, 1 and 2 (h/dx = 3, u0 = 0.02 c,
    validation/data) merge into one sigma(s_ff) table: sigma is proportional to s_ff within 10 % (C of
    each scale), the inverse map returns a measured s_ff at its own sigma and interpolates between them,
    and tables of another temperature or h/dx are refused."""
    from pathlib import Path

    from warpsph.calibration import s_ff_for_sigma

    data = Path(__file__).resolve().parents[1] / "validation" / "data"
    parts = [CalibrationTable.load(data / f"laplace_thermal_cpu_hdx3_m0.02{s}.json") for s in ("_s0.5", "", "_s2")]
    t = CalibrationTable.merge(parts)
    assert len(t.laplace) == sum(len(p.laplace) for p in parts) and len(t.meta["merged"]) == 3
    c = [p.sigma_coefficient for p in parts]
    assert max(c) / min(c) < 1.1
    s_ff = [p.laplace[0].s_ff for p in parts]
    sig = [np.mean([q.sigma for q in p.laplace]) for p in parts]
    assert s_ff_for_sigma(t, sig[1], dx=parts[1].laplace[0].dx) == pytest.approx(s_ff[1], rel=1e-6)
    mid = s_ff_for_sigma(t, 0.5 * (sig[1] + sig[2]), dx=parts[1].laplace[0].dx)
    assert s_ff[1] < mid < s_ff[2]
    with pytest.raises(ValueError, match="outside"):
        s_ff_for_sigma(t, 0.0728, dx=parts[1].laplace[0].dx)  # water lies below s_ff x 0.5
    # the coefficient of one scale's table extrapolates: it gives each other scale's s_ff at that scale's sigma
    # to within the 10 % C varies by, and water's s_ff below the table
    from warpsph.calibration import s_ff_by_coefficient

    dx = parts[1].laplace[0].dx
    for k in (0, 2):
        assert s_ff_by_coefficient(parts[1], sig[k], dx=dx) == pytest.approx(s_ff[k], rel=0.1)
    assert s_ff_by_coefficient(parts[1], 0.0728, dx=dx) == pytest.approx(s_ff[1] * 0.0728 / sig[1], rel=0.1)
    with pytest.raises(ValueError, match="s_ff_by_coefficient"):
        s_ff_for_sigma(parts[1], 0.0728, dx=dx)  # one s_ff: no interpolation
    with pytest.raises(ValueError, match="noise speeds"):
        CalibrationTable.merge([parts[1], CalibrationTable.load(data / "laplace_thermal_cpu_hdx3_m0.01.json")])
    with pytest.raises(ValueError, match="h/dx"):
        CalibrationTable.merge([parts[1], CalibrationTable.load(data / "laplace_thermal_cuda_hdx4_m0.02.json")])
