"""Calibration of the pairwise force: s_ff -> surface tension, s_fs / s_ff -> contact angle.

The analytic first guesses of model.md sec. 8 (:func:`warpsph.scene.first_guess_s_ff`,
:func:`warpsph.scene.first_guess_s_fs_ratio`) are only that; this module measures the maps
and stores them in a :class:`CalibrationTable` (JSON) together with the model options they
hold for (:meth:`warpsph.Parameters.options`: profile, EOS, wall pressure, kernel
normalisation, h/dx, clamp).

- Laplace test (model.md sec. 8 (a)): a free droplet (g = 0) of radius R relaxes (damped),
  then the mechanical pressure P_mech (the exact virial of the SPH pressure term plus the pair virial)
  in a central probe is averaged over a window of steps; sigma = P_mech R / 2. Each point gives
  the coefficient C of sigma = C s_ff n0^2 h^5 (n0 the lattice number density).
- Sessile droplets (model.md sec. 8): a droplet on a flat wall (g = 0) relaxes, then the cap-fit
  angle (:func:`warpsph.analysis.contact_angle_cap_fit`) is averaged over a window.

Scale invariance. With the sound speed at the stability minimum c_min ~ sqrt(s_ff) (what
:func:`warpsph.scene.water_parameters` chooses) and g = 0, a static state depends on s_ff only
through sigma_hat = sigma / (n0^2 h^5), which has the units of s_ff [N]; the static angle
depends on s_fs / s_ff alone. A table measured at one dx therefore serves any dx at the same
h/dx and options: :func:`s_ff_for_sigma` interpolates s_ff(sigma_hat), :func:`s_fs_for_angle`
interpolates the ratio(theta), both raising ValueError outside the measured range;
:func:`s_ff_by_coefficient` extrapolates s_ff by sigma proportional to s_ff (a table of one s_ff).
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from . import analysis, heightfield
from .params import KernelNormalisation, Parameters, lattice_number_density
from .scene import (
    SceneBuilder,
    cap_radius,
    first_guess_contact_angle,
    lattice_domain,
    wall_depth,
    water_parameters,
)

__all__ = [
    "LaplacePoint",
    "AnglePoint",
    "CalibrationTable",
    "RelaxationSchedule",
    "measure_laplace",
    "measure_contact_angle",
    "measure_laplace_batch",
    "measure_contact_angles",
    "subset_snapshot",
    "calibrate",
    "reduced_surface_tension",
    "pressure_term_virial",
    "measure_laplace_thermal",
    "LAPLACE_GEOMETRIES",
    "check_column_length",
    "s_ff_for_sigma",
    "s_ff_by_coefficient",
    "check_calibration_inputs",
    "ratio_for_angle",
    "ratio_bracket_for_angle",
    "start_spread",
    "unsettled_ratios",
    "START_SPREAD_TOL",
    "UnsettledAngleWarning",
    "s_fs_for_angle",
    "angle_for_ratio",
    "plot_tables",
]

TABLE_VERSION = 1
REFERENCE_DX = 1.0e-4
"""Lattice spacing [m] calibration runs use; only a unit (see the module docstring)."""
LAPLACE_GEOMETRIES = ("sphere", "cylinder")
"""Laplace-test bodies: free droplets (P = 2 sigma / R) or liquid columns across a periodic axis (P = sigma / R)."""


@dataclass(frozen=True)
class RelaxationSchedule:
    """How a calibration run reaches and samples its static state.

    Attributes:
        relax_steps: Damped relaxation steps (s ramps over the first ``ramp_steps``).
        relax_damping: Velocity fraction removed per relaxation step (the friction of the anneal).
        anneal_steps: The last this many relaxation steps before the quench are a Langevin anneal
            (:attr:`warpsph.Parameters.anneal_steps`): noise of RMS speed ``anneal_speed`` [m/s]
            per component at its start, its temperature falling linearly to 0. It shakes the
            droplet out of the arrangement it froze in, which otherwise fixes its contact angle
            near its start (validation/REPORT.md). 0: none.
        anneal_speed: [m/s].
        quench_steps: Damped steps after the anneal, the relaxation's last
            (:attr:`warpsph.Parameters.quench_steps`): they damp out the sound the anneal leaves.
        ramp_steps: Steps of the s ramp.
        settle_steps: Undamped (viscous, physical-time) steps between the relaxation and the window.
            Needed for contact angles: under the damping the contact line is overdamped and stays
            where it started (validation/REPORT.md, start-state check).
        measure_steps: Undamped steps after the settling over which the measurement is averaged.
        samples: Snapshots taken, evenly over ``measure_steps`` (the last at its end).
        trace_every: During the settling, also measure every this many steps (0: never); the
            values go to the ``trace`` list of the measurement functions.
    """

    relax_steps: int = 1500
    relax_damping: float = 0.02
    ramp_steps: int = 200
    anneal_steps: int = 0
    anneal_speed: float = 0.0
    quench_steps: int = 0
    measure_steps: int = 300
    samples: int = 6
    settle_steps: int = 0
    trace_every: int = 0

    def with_anneal(self, params: Parameters, duration: float, mach: float, quench_steps: int = 0) -> "RelaxationSchedule":
        """This schedule with ``duration`` [s] of anneal and then ``quench_steps`` damped steps appended
        to its relaxation: anneal steps at ``params.nominal_dt()``, noise u0 = ``mach`` c
        (``params.sound_speed``). ``duration`` 0: unchanged (and no quench)."""
        if duration <= 0.0 and quench_steps == 0:
            return self
        steps = round(duration / params.nominal_dt()) if duration > 0.0 else 0
        if steps == 0 or quench_steps < 0:
            raise ValueError(f"anneal of {duration!r} s ({steps} steps of {params.nominal_dt():.3g} s) with quench_steps = "
                             f"{quench_steps!r}: a quench needs an anneal of at least one step and a count >= 0")
        return dataclasses.replace(self, relax_steps=self.relax_steps + steps + quench_steps, anneal_steps=steps,
                                   anneal_speed=mach * params.sound_speed, quench_steps=quench_steps)

    def __post_init__(self):
        for name in ("relax_steps", "anneal_steps", "quench_steps", "settle_steps", "trace_every"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} = {getattr(self, name)!r}; it must be >= 0")
        if self.samples < 1 or self.measure_steps < self.samples:
            raise ValueError(
                f"samples = {self.samples!r}, measure_steps = {self.measure_steps!r}; need 1 <= samples <= measure_steps"
            )


@dataclass(frozen=True)
class LaplacePoint:
    """One Laplace-test droplet.

    Attributes:
        s_ff: Fluid-fluid strength [N].
        radius_over_h: Requested radius / h.
        radius: Measured radius (3 N / (4 pi n_probe))^(1/3) [m] (a column: (N / (pi n_probe L))^(1/2)).
        pressure: Window mean of P_mech in the central probe [Pa].
        pressure_error: Standard error of that mean [Pa] (samples treated as independent;
            :func:`measure_laplace_thermal`: from block means).
        eos: Window mean of (1/V) sum P_i / n_i [Pa], the EOS form of the pressure-term part
            that :func:`warpsph.analysis.probe_pressure` uses.
        pair_virial: Window mean of the pairwise-force virial [Pa].
        pressure_virial: Window mean of the exact Irving-Kirkwood virial of the SPH pressure
            term [Pa] (:func:`pressure_term_virial`); ``pressure`` uses this one.
        pressure_eos_form: Window mean of analysis.probe_pressure's total (EOS form) [Pa].
        sigma: P_mech R / 2 [N/m] (a column: P_mech R).
        sigma_hat: sigma / (n0^2 h^5) [N].
        coefficient: C = sigma_hat / s_ff.
        count: Fluid particles; probe_count: particles in the probe (last sample).
        probe_radius: [m].
        dx: Lattice spacing [m].
        pressure_drift: Mean of P_mech over the window's second half minus its first half [Pa]
            (the difference of two half-window means has about twice the error of the window mean,
            so a drift well beyond 2 ``pressure_error`` says the window did not sample a steady state;
            nan in tables written before it was recorded).
        geometry: ``"sphere"`` (a free droplet, P = 2 sigma / R) or ``"cylinder"`` (a liquid column
            across a periodic axis, P = sigma / R).
    """

    s_ff: float
    radius_over_h: float
    radius: float
    pressure: float
    pressure_error: float
    eos: float
    pair_virial: float
    pressure_virial: float
    pressure_eos_form: float
    sigma: float
    sigma_hat: float
    coefficient: float
    count: int
    probe_count: int
    probe_radius: float
    dx: float
    pressure_drift: float = math.nan
    geometry: str = "sphere"


@dataclass(frozen=True)
class AnglePoint:
    """One sessile droplet.

    Attributes:
        ratio: s_fs / s_ff.
        theta: Window mean of the cap-fit angle [degrees].
        theta_error: Standard deviation over the window's samples combined with the mean fit error [degrees].
        theta_height_radius: Window mean of 2 atan(H / a) [degrees] (a cross-check).
        initial_angle: Initial cap angle [degrees].
        equivalent_radius: (3 V / 4 pi)^(1/3) of the droplet [m].
        count: Fluid particles.
        dx: Lattice spacing [m].
        lowest_height: Window mean of the lowest height above the wall plane [m] of the droplet's
            fluid particles on or above it (0.19-0.33 dx for droplets in contact on the GPU; above
            ``LIFT_OFF`` dx it left the wall). Particles below the plane are counted in ``in_wall``.
        detached: Fluid particles of the droplet with summation density below n0 / 2 at the
            window's last sample (evaporated by an anneal, or flung out), excluded from no fit.
        in_wall: Fluid particles of the droplet below the wall plane at the window's last sample:
            liquid that seeped into the wall lattice (``Parameters.wall_repulsion`` keeps it out).
    """

    ratio: float
    theta: float
    theta_error: float
    theta_height_radius: float
    initial_angle: float
    equivalent_radius: float
    count: int
    dx: float
    lowest_height: float = math.nan
    detached: int = 0
    in_wall: int = 0

    #: lowest particle this far above the wall plane [dx]: no contact layer left (droplets in
    #: contact measured 0.19-0.33 dx on the GPU; ones that left the wall 0.55-13 dx)
    LIFT_OFF = 0.5

    @property
    def lifted_off(self) -> bool:
        """The droplet left the wall (g = 0): its angle is not a contact angle."""
        return math.isfinite(self.lowest_height) and self.lowest_height > self.LIFT_OFF * self.dx


@dataclass
class CalibrationTable:
    """Measured sigma(s_ff) and theta(s_fs / s_ff) for one h/dx and one set of model options.

    Attributes:
        h_over_dx: Kernel support over lattice spacing.
        options: :meth:`Parameters.options` of the runs (the table holds only for these).
        laplace: Laplace-test points.
        angles: Sessile-droplet points.
        meta: How it was measured: device, schedule, droplet sizes, date, version.
    """

    h_over_dx: float
    options: dict[str, Any]
    laplace: list[LaplacePoint] = field(default_factory=list)
    angles: list[AnglePoint] = field(default_factory=list)
    meta: dict[str, Any] = field(default_factory=dict)

    # -- the fit -------------------------------------------------------------------------------

    @property
    def sigma_coefficient(self) -> float:
        """Mean C of sigma = C s_ff n0^2 h^5 over the Laplace points (nan without points)."""
        c = [p.coefficient for p in self.laplace]
        return float(np.mean(c)) if c else math.nan

    @property
    def sigma_coefficient_scatter(self) -> float:
        """Sample standard deviation of C over the Laplace points (nan for fewer than 2)."""
        c = [p.coefficient for p in self.laplace]
        return float(np.std(c, ddof=1)) if len(c) > 1 else math.nan

    @classmethod
    def merge(cls, tables: Sequence["CalibrationTable"]) -> "CalibrationTable":
        """One table holding the points of ``tables``, measured at one h/dx and one set of model options
        (e.g. constant-temperature Laplace tables of several s_ff scales, so that :func:`s_ff_for_sigma`
        can interpolate between them). ``meta`` lists the tables' metas. ValueError when h/dx, options or
        the Laplace test's noise speed u0 / c differ (0 for the relaxed, noise-free test)."""
        tables = list(tables)
        if not tables:
            raise ValueError("no tables to merge")
        first = tables[0]
        for t in tables[1:]:
            if not math.isclose(t.h_over_dx, first.h_over_dx):
                raise ValueError(f"tables of h/dx {first.h_over_dx:g} and {t.h_over_dx:g} cannot be merged")
            diff = {k for k in set(t.options) | set(first.options) if not _same(t.options.get(k), first.options.get(k))}
            if diff:
                raise ValueError(f"tables of other model options cannot be merged (they differ in {sorted(diff)})")
        # run_laplace_thermal writes meta["thermal"], calibrate meta["laplace_thermal"]; neither: no noise
        machs = {float((t.meta.get("thermal") or t.meta.get("laplace_thermal") or {}).get("mach", 0.0)) for t in tables}
        if len(machs) > 1:
            raise ValueError(f"tables of other noise speeds u0 / c ({sorted(machs, key=str)}) cannot be merged: "
                             "sigma depends on the temperature")
        return cls(h_over_dx=first.h_over_dx, options=dict(first.options),
                   laplace=[p for t in tables for p in t.laplace], angles=[a for t in tables for a in t.angles],
                   meta={"merged": [dict(t.meta) for t in tables]})

    # -- JSON ----------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        return {
            "version": TABLE_VERSION,
            "h_over_dx": self.h_over_dx,
            "options": dict(self.options),
            "sigma_coefficient": self.sigma_coefficient,
            "sigma_coefficient_scatter": self.sigma_coefficient_scatter,
            "laplace": [dataclasses.asdict(p) for p in self.laplace],
            "angles": [dataclasses.asdict(p) for p in self.angles],
            "meta": dict(self.meta),
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "CalibrationTable":
        if d.get("version") != TABLE_VERSION:
            raise ValueError(f"calibration table version {d.get('version')!r}; this warpsph reads version {TABLE_VERSION}")
        return cls(
            h_over_dx=float(d["h_over_dx"]),
            options=dict(d["options"]),
            laplace=[LaplacePoint(**p) for p in d.get("laplace", [])],
            angles=[AnglePoint(**p) for p in d.get("angles", [])],
            meta=dict(d.get("meta", {})),
        )

    def save(self, path: str | Path) -> Path:
        """Write the table as JSON (nan written as null)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(_nan_to_none(self.to_dict()), indent=1) + "\n")
        return path

    @classmethod
    def load(cls, path: str | Path) -> "CalibrationTable":
        return cls.from_dict(_none_to_nan(json.loads(Path(path).read_text())))

    def check_options(self, params: Parameters) -> None:
        """ValueError when ``params``' model options differ from the table's."""
        mine = {k: v for k, v in self.options.items()}
        theirs = params.options()
        diff = {k: (mine.get(k), theirs.get(k)) for k in set(mine) | set(theirs) if not _same(mine.get(k), theirs.get(k))}
        if diff:
            raise ValueError(f"the calibration table holds for other model options: {diff} (table, params)")


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-9)
    return a == b


def _nan_to_none(o):
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, dict):
        return {k: _nan_to_none(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_nan_to_none(v) for v in o]
    return o


_FLOAT_FIELDS = {f.name for f in dataclasses.fields(LaplacePoint) if f.type == "float"} | {
    f.name for f in dataclasses.fields(AnglePoint) if f.type == "float"
}


def _none_to_nan(o, key=None):
    if o is None and key in _FLOAT_FIELDS | {"sigma_coefficient", "sigma_coefficient_scatter"}:
        return math.nan
    if isinstance(o, dict):
        return {k: _none_to_nan(v, k) for k, v in o.items()}
    if isinstance(o, list):
        return [_none_to_nan(v, key) for v in o]
    return o


# =============================================================================================
# measurements
# =============================================================================================


def _window(sim, schedule: RelaxationSchedule, measure: Callable[[Any], Any], trace: list | None = None,
            settle_measure: Callable[[Any], Any] | None = None, *, checkpoint: str | Path | None = None,
            checkpoint_every: int = 2000, run_key: dict | None = None) -> list:
    """Relax, settle (tracing ``settle_measure``, default ``measure``), then sample ``measure``.

    The sim starts at step 0. With ``checkpoint`` (an HDF5 path) the steps are cut into pieces of
    at most ``checkpoint_every`` and the state, the samples and the trace entries taken so far are
    saved after each piece (with ``run_key``, which a resume must match, and the run time [s] up to
    the save); a call that finds the file continues from it and returns, and appends to ``trace``,
    what the uninterrupted call with the same checkpoint settings would have. (Each piece is its
    own ``Simulation.run`` call, whose fresh neighbour list changes sums at round-off level, so a
    checkpointed run and one without a checkpoint differ at round-off.) Measurements must be
    plain numbers and sequences of them: they go through JSON.
    """
    settle_measure = measure if settle_measure is None else settle_measure
    relax_end = schedule.relax_steps
    settle_end = relax_end + schedule.settle_steps
    traced = trace is not None and schedule.trace_every > 0
    events: dict[int, list[str]] = {}  # step -> what is measured there, in order
    if traced:
        s = relax_end
        while s < settle_end:
            s = min(s + schedule.trace_every, settle_end)
            events.setdefault(s, []).append("trace")
    for k in range(1, schedule.samples + 1):
        events.setdefault(settle_end + schedule.measure_steps * k // schedule.samples, []).append("sample")
    stops = set(events) | {relax_end, settle_end}
    if checkpoint is not None:
        if int(checkpoint_every) != checkpoint_every or checkpoint_every < 1:
            raise ValueError(f"checkpoint_every = {checkpoint_every!r}; it must be a whole number of steps >= 1")
        stops |= set(range(checkpoint_every, max(stops), checkpoint_every))
    stops = sorted(s for s in stops if s > 0)
    key = {"schedule": dataclasses.asdict(schedule), "checkpoint_every": int(checkpoint_every), "traced": bool(traced),
           **({"run": run_key} if run_key is not None else {})}
    key = json.loads(json.dumps(key))  # as a saved key reads back (tuples as lists)
    out: list = []
    entries: list = []  # what this call appends to ``trace``
    t_call, before = time.perf_counter(), 0.0
    if checkpoint is not None and Path(checkpoint).exists():
        out, entries, before = _resume_window(sim, checkpoint, key, stops)
        if trace is not None:
            trace.extend(entries)
    for stop in stops:
        if stop <= sim.step_count:
            continue
        sim.run(steps=stop - sim.step_count)
        for what in events.get(stop, ()):
            snap = sim.snapshot()
            if what == "trace":
                entry = (sim.step_count, sim.time, settle_measure(snap))
            else:
                out.append(measure(snap))
                entry = (sim.step_count, sim.time, out[-1])
            if trace is not None:
                entries.append(entry)
                trace.append(entry)
        if checkpoint is not None and stop != stops[-1]:
            from .checkpoint import write_checkpoint

            write_checkpoint(checkpoint, sim, metadata={"window": {**key, "elapsed_s": before + time.perf_counter() - t_call,
                                                                   "samples": _plain(out), "trace": _plain(entries)}})
    return out


def _plain(o):
    """``o`` as JSON's types (lists, floats, ints), to write a checkpoint's samples exactly."""
    if isinstance(o, (list, tuple, np.ndarray)):
        return [_plain(v) for v in o]
    if isinstance(o, (bool, np.bool_)):
        return bool(o)
    if isinstance(o, (int, np.integer)):
        return int(o)
    if isinstance(o, (float, np.floating)):
        return float(o)
    raise TypeError(f"a window measurement holds {type(o).__name__!r}; checkpoints keep numbers and sequences only")


def _resume_window(sim, path, key: dict, stops: list[int]) -> tuple[list, list, float]:
    """Restore a calibration window from ``path``; returns its samples, its trace entries and the run time [s] up
    to its save."""
    from .checkpoint import CheckpointError, read_checkpoint, restore

    _, snap = read_checkpoint(path, params=sim.params)
    saved = snap.extra["metadata"].get("window")
    if saved is None:
        raise CheckpointError(f"checkpoint {str(path)!r} is no calibration window (no window metadata)")
    mine = {k: saved.get(k) for k in key}
    if mine != key:
        diff = sorted(k for k in key if mine[k] != key[k])
        raise CheckpointError(f"checkpoint {str(path)!r} holds another run (it differs in {diff}): {mine}, not {key}")
    if snap.step not in stops:
        raise CheckpointError(f"checkpoint {str(path)!r} is at step {snap.step}, where this run saves no checkpoint")
    restore(sim, snap)
    entries = [(int(e[0]), float(e[1]), e[2]) for e in saved["trace"]]
    return list(saved["samples"]), entries, float(saved.get("elapsed_s", 0.0))


def reduced_surface_tension(sigma: float, *, dx: float, h_over_dx: float, normalisation=KernelNormalisation.EXACT) -> float:
    """sigma_hat = sigma / (n0^2 h^5) [N] for sigma [N/m] on a lattice of spacing dx [m]."""
    h = h_over_dx * dx
    n0 = lattice_number_density(dx, h, KernelNormalisation(normalisation))
    return sigma / (n0 * n0 * h**5)


def _quintic_dw_dr(r: np.ndarray, h: float, a: float) -> np.ndarray:
    q = r / h
    d = np.maximum(3.0 - 3.0 * q, 0.0) ** 4
    d -= 6.0 * np.maximum(2.0 - 3.0 * q, 0.0) ** 4
    d += 15.0 * np.maximum(1.0 - 3.0 * q, 0.0) ** 4
    return -15.0 * a / h * d


def pressure_term_virial(snapshot, params: Parameters, probe: "analysis.ProbePressure",
                         per_particle: np.ndarray | None = None) -> float:
    """Exact Irving-Kirkwood virial of the SPH pressure term (model.md sec. 4) in ``probe`` [Pa].

        P_p = (1 / (6 V)) sum_{i in V} sum_j r_ij . F^p_ij,
        F^p_ij = -(P_i / n_i^2 + P_j / n_j^2) dW/dr(r_ij) e_ij

    with the probe's V and particles. In a uniform lattice this equals (1/V) sum P_i / n_i
    (sum_j r W'(r) = -3 n), the form :func:`warpsph.analysis.probe_pressure` uses; in a relaxed,
    disordered droplet the two differ by ~1 % of P_i, as much as the Laplace pressure itself.
    Solid neighbours enter with their own n and P (own-summation walls). ``per_particle``: the
    per-particle sums -sum_j (P_i/n_i^2 + P_j/n_j^2) dW/dr r_ij [N m] aligned with the snapshot
    (:meth:`warpsph.Simulation.pair_virials`, computed on the device; solids there mirrored unless
    WALL_SUMMATION), summed over the probe instead of the host neighbour search.
    """
    from .params import kernel_constant

    x = np.asarray(snapshot.positions, dtype=np.float64)
    n = np.asarray(snapshot.number_density, dtype=np.float64)
    P = np.asarray(snapshot.pressure, dtype=np.float64)
    dom = params.domain
    fl = analysis.fluid_mask(snapshot, params)
    idx = np.flatnonzero(fl & analysis.in_probe(x, probe.centre, probe.radius, axis=probe.axis, domain=dom))
    if per_particle is not None:
        return float(np.sum(np.asarray(per_particle, dtype=np.float64)[idx])) / (6.0 * probe.volume)
    a = kernel_constant(params.h, params.kernel_normalisation)
    pn2 = np.where(n > 0.0, P / np.where(n > 0.0, n, 1.0) ** 2, 0.0)
    total = 0.0
    for i, j, dij in analysis.iter_neighbour_pairs(x, params.h, queries=x[idx], domain=dom):
        gi = idx[i]
        keep = gi != j
        gi, j, dij = gi[keep], j[keep], dij[keep]
        r = np.sqrt(np.einsum("ij,ij->i", dij, dij))
        total += float(np.sum(-(pn2[gi] + pn2[j]) * _quintic_dw_dr(r, params.h, a) * r))
    return total / (6.0 * probe.volume)


def measure_laplace(*, radius_over_h: float, **kwargs) -> LaplacePoint:
    """Laplace test of one droplet; see :func:`measure_laplace_batch` (same arguments)."""
    return measure_laplace_batch(radii_over_h=[radius_over_h], **kwargs)[0]


def measure_laplace_batch(
    *,
    radii_over_h: Sequence[float],
    h_over_dx: float = 4.0,
    s_ff_scale: float = 1.0,
    dx: float = REFERENCE_DX,
    schedule: RelaxationSchedule = RelaxationSchedule(),
    device=None,
    probe_radius_over_h: float | None = None,
    geometry: str = "sphere",
    column_length_over_h: float = 4.0,
    **overrides,
) -> list[LaplacePoint]:
    """Laplace test (model.md sec. 8 (a)): sigma from P_mech = 2 sigma / R of free droplets.

    Every droplet of ``radii_over_h`` (radius in units of h) is a lattice ball in one closed box,
    in a row along x with 4 h of room around each, g = 0, s_ff = ``s_ff_scale`` times the first
    guess for water (:func:`warpsph.scene.first_guess_s_ff`). They never interact (4 h > h
    apart), so one run measures them all: on a GPU that fills the device instead of running
    small droplets one by one. Each probe is centred on its droplet's centre of mass, of radius
    min(R / 2, R - 1.5 h) (at least h / 2) unless given: every particle in it has its whole
    support inside the droplet's bulk. The window's samples follow the relaxation (and the
    schedule's anneal and quench); ``pressure_error`` treats them as independent.

    ``geometry="cylinder"``: liquid columns of radius R instead
    (:meth:`warpsph.scene.SceneBuilder.add_column`), across a box periodic along y of length
    ``column_length_over_h`` h (3 h up to 0.8 x 2 pi R: a longer column breaks up), each probed by a
    cylinder of the same radius rule spanning that length; P_mech = sigma / R. A column of R = 20 h
    and L = 4 h holds 3 L / (4 R) = 15 % of the particles of a droplet of that radius (memory and time
    per step), but its sigma is less precise: half the pressure signal, read in a probe of
    pi r_p^2 L instead of 4/3 pi r_p^3, so the error of sigma in the same window is 2 sqrt(4 r_p / (3 L))
    times the droplet's (3.7 at R = 20 h, r_p = R / 2, L = 4 h), and at equal precision a column costs
    about 4 r_p / R (2) times the droplet's particle-steps. Only under noise
    (:func:`measure_laplace_thermal`) is a column a liquid: a relaxed, solid-like one can hold an axial
    stress along its fixed periodic length that the probe's mean of the three normal stresses reads.
    """
    run = _LaplaceRun(radii_over_h, h_over_dx, s_ff_scale, dx, device, probe_radius_over_h, dict(
        relax_steps=schedule.relax_steps, ramp_steps=schedule.ramp_steps, relax_damping=schedule.relax_damping,
        anneal_steps=schedule.anneal_steps, anneal_speed=schedule.anneal_speed, quench_steps=schedule.quench_steps,
        **overrides), geometry, column_length_over_h)
    samples = _window(run.sim, schedule, run.measure)
    return run.points(samples, lambda P: float(P.std(ddof=1) / math.sqrt(len(P))) if len(P) > 1 else math.nan)


def measure_laplace_thermal(
    *,
    radii_over_h: Sequence[float],
    mach: float,
    h_over_dx: float = 4.0,
    s_ff_scale: float = 1.0,
    dx: float = REFERENCE_DX,
    relax_steps: int = 1500,
    equilibrate_steps: int = 3000,
    window_steps: int = 20000,
    sample_every: int = 100,
    block: int = 10,
    device=None,
    probe_radius_over_h: float | None = None,
    ramp_steps: int | None = None,
    relax_damping: float = 0.02,
    checkpoint: str | Path | None = None,
    checkpoint_every: int = 20,
    geometry: str = "sphere",
    column_length_over_h: float = 4.0,
    **overrides,
) -> list[LaplacePoint]:
    """Laplace test of a liquid at constant temperature: P_mech time-averaged under the anneal's noise.

    A relaxed PF-SPH droplet at rest holds the stress of the arrangement it froze in, and its
    probe pressure is no Laplace pressure (validation/REPORT.md: it even rises with R). Here the
    droplets of :func:`measure_laplace_batch` relax ``relax_steps`` steps damped by ``relax_damping``
    (s ramped over ``ramp_steps``, default min(200, relax_steps)), then stay under
    the Langevin noise of the anneal at a constant RMS speed u0 = ``mach`` c per component
    (:attr:`warpsph.Parameters.anneal_cool_steps` = 1: no cooling within the window) for
    ``equilibrate_steps``, then P_mech (kinetic term included) is sampled every ``sample_every``
    steps over ``window_steps``; mechanical equilibrium of a liquid then gives <P_mech> = 2 sigma(T) / R
    (vacuum outside), sigma at that temperature. ``pressure_error`` is the standard error of the
    means of blocks of ``block`` samples (successive samples are correlated). The run never leaves
    the relaxation (t stays 0). ``geometry`` and ``column_length_over_h``: as in
    :func:`measure_laplace_batch` (columns: <P_mech> = sigma / R).

    ``checkpoint``: an HDF5 file (:func:`warpsph.checkpoint.write_checkpoint`) that holds the state
    and the samples taken so far, written every ``checkpoint_every`` samples (and every
    ``checkpoint_every * sample_every`` steps before the window). If it exists when the call starts,
    the run continues from it (its parameters, radii, probe radii, sampling and ``checkpoint_every``
    must be this call's, else :class:`warpsph.checkpoint.CheckpointError`, a ValueError) and returns the same points, bit for bit, as a run with the
    same checkpoint settings that was never stopped: a run killed by a time limit loses at most
    ``checkpoint_every`` samples. (Each save before the window starts another ``Simulation.run`` call,
    whose neighbour-list rebuild changes the sums at round-off level, so a run with a checkpoint and one
    without agree to that level, not bitwise.)
    The file is left in place; the caller removes it once the points are kept.
    """
    if not (math.isfinite(mach) and mach > 0.0):
        raise ValueError(f"mach = {mach!r}; the noise speed / c must be a finite number > 0")
    for name, v, least in (("relax_steps", relax_steps, 0), ("equilibrate_steps", equilibrate_steps, 0),
                           ("window_steps", window_steps, 1), ("sample_every", sample_every, 1), ("block", block, 1),
                           ("checkpoint_every", checkpoint_every, 1)):
        if int(v) != v or v < least:
            raise ValueError(f"{name} = {v!r}; it must be a whole number >= {least}")
    n_samples = window_steps // sample_every
    if n_samples < 2 * block:
        raise ValueError(f"window_steps // sample_every = {n_samples} samples; need at least 2 blocks of {block}")
    hot = equilibrate_steps + window_steps + 1
    c = water_parameters(dx, h_over_dx=h_over_dx, sigma=_sigma_for_scale(s_ff_scale), gravity=0.0, **overrides).sound_speed
    run = _LaplaceRun(radii_over_h, h_over_dx, s_ff_scale, dx, device, probe_radius_over_h, dict(
        relax_steps=relax_steps + hot, ramp_steps=min(200, relax_steps) if ramp_steps is None else ramp_steps,
        relax_damping=relax_damping, anneal_steps=hot,
        anneal_cool_steps=1, anneal_speed=mach * c, **overrides), geometry, column_length_over_h)
    first = relax_steps + equilibrate_steps
    # what a checkpoint must share with this call (plain ints and floats: they go through JSON); the steps between
    # saves before the window are among them, as each Simulation.run call rebuilds the neighbour list
    sampling = {"radii_over_h": [float(r) for r in radii_over_h], "probe_radii": [float(r) for r in run.probe_radii],
                "geometry": geometry,
                "periodic_length": float(run.params.domain.size[run.axis]) if run.axis is not None else None,
                "window_start_step": int(first), "sample_every": int(sample_every),
                "samples": int(n_samples), "checkpoint_every": int(checkpoint_every)}
    t_call, before = time.perf_counter(), 0.0  # run time [s] up to the checkpoint's save, kept in it
    samples = []
    if checkpoint is not None and Path(checkpoint).exists():
        samples, before = _resume_thermal(run, checkpoint, sampling)

    def save():
        _save_thermal(run, checkpoint, {**sampling, "elapsed_s": before + time.perf_counter() - t_call}, samples)

    # without a checkpoint the steps before the window are one call, as before checkpoints existed
    chunk = checkpoint_every * sample_every if checkpoint is not None else max(first, 1)
    while run.sim.step_count < first:
        run.sim.run(steps=min(chunk, first - run.sim.step_count))
        save()
    while len(samples) < n_samples:
        run.sim.run(steps=sample_every)
        samples.append(run.measure(run.sim.snapshot()))
        if len(samples) % checkpoint_every == 0 and len(samples) < n_samples:
            save()

    def block_error(P):
        nb = len(P) // block
        means = P[: nb * block].reshape(nb, block).mean(axis=1)
        return float(means.std(ddof=1) / math.sqrt(nb))

    return run.points(samples, block_error)


def _save_thermal(run, path, sampling: dict, samples: list):
    """Write the state of a thermal Laplace run and its samples to ``path`` (nothing if None)."""
    if path is None:
        return
    from .checkpoint import write_checkpoint

    def row(pr, pv, n):  # plain floats and ints: JSON gives them back exactly
        d = {f.name: float(getattr(pr, f.name)) for f in dataclasses.fields(pr) if f.name not in ("centre", "count", "axis")}
        return {**d, "centre": [float(v) for v in pr.centre], "count": int(pr.count),
                "axis": None if pr.axis is None else int(pr.axis),
                "pressure_virial": float(pv), "fluid_count": int(n)}

    rows = [[row(*d) for d in smp] for smp in samples]
    write_checkpoint(path, run.sim, metadata={"laplace_thermal": {**sampling, "taken": rows}})


_SAMPLING_DEFAULTS = {"geometry": "sphere", "periodic_length": None}


def _resume_thermal(run, path, sampling: dict) -> tuple[list, float]:
    """Restore a thermal Laplace run from ``path``; returns the samples it had taken and the run
    time [s] up to its save."""
    from .checkpoint import CheckpointError, read_checkpoint, restore

    _, snap = read_checkpoint(path, params=run.sim.params)
    saved = snap.extra["metadata"].get("laplace_thermal")
    if saved is None:
        raise CheckpointError(f"checkpoint {str(path)!r} is no thermal Laplace run (no laplace_thermal metadata)")
    # keys added after the first checkpoints were written take their values of then (droplets)
    mine = {k: saved.get(k, _SAMPLING_DEFAULTS.get(k)) for k in sampling}
    if mine != sampling:
        raise CheckpointError(f"checkpoint {str(path)!r} holds another run: {mine}, not {sampling}")
    rows = saved["taken"]
    first = sampling["window_start_step"]
    want = first + len(rows) * sampling["sample_every"]
    if snap.step != want and not (not rows and snap.step < first):
        raise CheckpointError(f"checkpoint {str(path)!r} is at step {snap.step}; its {len(rows)} samples put it at {want}")
    restore(run.sim, snap)
    fields = [f.name for f in dataclasses.fields(analysis.ProbePressure)]
    return [[(analysis.ProbePressure(**{k: (np.asarray(d[k]) if k == "centre" else d.get(k) if k == "axis" else d[k]) for k in fields}),
              d["pressure_virial"], d["fluid_count"]) for d in smp] for smp in rows], float(saved.get("elapsed_s", 0.0))


def check_column_length(column_length_over_h: float, radii_over_h: Sequence[float]) -> None:
    """ValueError unless a Laplace column's periodic length L [h] is at least 3 h (Parameters' least periodic
    length) and below 0.8 x 2 pi R of the thinnest column: a column longer than its circumference breaks up
    into droplets (Rayleigh-Plateau)."""
    if not (math.isfinite(column_length_over_h) and column_length_over_h >= 3.0):
        raise ValueError(f"column_length_over_h = {column_length_over_h!r}; the periodic length must be >= 3 h")
    r = min(radii_over_h)
    if column_length_over_h >= 1.6 * math.pi * r:
        raise ValueError(f"column_length_over_h = {column_length_over_h!r} with R = {r:g} h: a column longer than its "
                         f"circumference 2 pi R breaks up (Rayleigh-Plateau); keep L < 0.8 x 2 pi R = {1.6 * math.pi * r:.3g} h")


class _LaplaceRun:
    """The free droplets of a Laplace batch, their simulation and their probe measurement."""

    def __init__(self, radii_over_h, h_over_dx, s_ff_scale, dx, device, probe_radius_over_h, params_kw,
                 geometry: str = "sphere", column_length_over_h: float = 4.0):
        from .simulation import Simulation

        radii = [float(r) for r in radii_over_h]
        if geometry not in LAPLACE_GEOMETRIES:
            raise ValueError(f"geometry = {geometry!r}; choose one of {LAPLACE_GEOMETRIES}")
        body = "column" if geometry == "cylinder" else "droplet"
        if not radii:
            raise ValueError(f"radii_over_h is empty; give at least one {body} radius / h")
        for r in radii:
            if not (math.isfinite(r) and r >= 1.5):
                raise ValueError(f"radius_over_h = {r!r}; the {body} needs R >= 1.5 h")
        h = h_over_dx * dx
        Rs = [r * h for r in radii]
        side = 2.0 * max(Rs) + 8.0 * h
        centres, x0 = [], 4.0 * h
        for R in Rs:
            centres.append(x0 + R)
            x0 += 2.0 * R + 4.0 * h
        self.axis = 1 if geometry == "cylinder" else None
        if self.axis is None:
            dom = lattice_domain(dx, (0.0, 0.0, 0.0), (x0 + 4.0 * h, side, side))
        else:
            check_column_length(column_length_over_h, radii)
            dom = lattice_domain(dx, (0.0, 0.0, 0.0), (x0 + 4.0 * h, column_length_over_h * h, side),
                                 periodic=(False, True, False))
        self.params = water_parameters(dx, h_over_dx=h_over_dx, sigma=_sigma_for_scale(s_ff_scale), gravity=0.0,
                                       domain=dom, **params_kw)
        b = SceneBuilder(self.params)
        mid = (0.5 * dom.size[1], 0.5 * side)
        for xc, R in zip(centres, Rs):
            if self.axis is None:
                b.add_droplet(x=xc, y=mid[0], z=mid[1], radius=R)
            else:
                b.add_column(axis=1, centre=(xc, mid[0], mid[1]), radius=R)
        scene = b.build("laplace", t_end=1.0)
        self.sim = Simulation(scene.params, scene.particles, device=device)
        x = np.array(scene.particles.positions, dtype=np.float64)
        if self.axis is not None:
            x[:, self.axis] = mid[0]  # a column's particles belong to the nearest axis, wherever they are along it
        self.label = _nearest_centre_labels(x, [(xc, mid[0], mid[1]) for xc in centres])
        self.probe_radii = [
            probe_radius_over_h * h if probe_radius_over_h is not None else max(min(0.5 * R, R - 1.5 * h), 0.5 * h)
            for R in Rs
        ]
        self.radii, self.dx, self.h_over_dx, self.geometry = radii, dx, h_over_dx, geometry

    def measure(self, snap):
        """Probe pressure parts of every droplet in ``snap`` (the simulation's current snapshot);
        the pair sums come from the device (:meth:`warpsph.Simulation.pair_virials`)."""
        pair, press = self.sim.pair_virials()
        out = []
        for k, rp in enumerate(self.probe_radii):
            mine = self.label[snap.ids] == k
            sub = subset_snapshot(snap, mine)
            pr = analysis.probe_pressure(sub, self.params, radius=rp, pair_virials=pair[mine], axis=self.axis)
            out.append((pr, pressure_term_virial(sub, self.params, pr, per_particle=press[mine]),
                        int(analysis.fluid_mask(sub, self.params).sum())))
        return out

    def points(self, samples, error: Callable[[np.ndarray], float]) -> list[LaplacePoint]:
        params, dx = self.params, self.dx
        s_ff = params.interaction[0][0]
        points = []
        for k, r in enumerate(self.radii):
            probes = [smp[k][0] for smp in samples]
            pv = np.array([smp[k][1] for smp in samples])
            P = np.array([v + p.pair_virial + p.kinetic for p, v in zip(probes, pv)])
            N = samples[-1][k][2]
            n_bulk = np.mean([p.count / p.volume for p in probes])
            if self.axis is None:  # a ball: N = 4/3 pi R^3 n, P = 2 sigma / R
                R_meas = (3.0 * N / (4.0 * math.pi * n_bulk)) ** (1.0 / 3.0)
                sigma = float(P.mean()) * R_meas / 2.0
            else:  # a column: N = pi R^2 L n, P = sigma / R
                R_meas = math.sqrt(N / (math.pi * n_bulk * params.domain.size[self.axis]))
                sigma = float(P.mean()) * R_meas
            sh = reduced_surface_tension(sigma, dx=dx, h_over_dx=self.h_over_dx, normalisation=params.kernel_normalisation)
            points.append(LaplacePoint(
                s_ff=s_ff,
                radius_over_h=r,
                radius=float(R_meas),
                pressure=float(P.mean()),
                pressure_error=error(P),
                eos=float(np.mean([p.eos for p in probes])),
                pair_virial=float(np.mean([p.pair_virial for p in probes])),
                pressure_virial=float(pv.mean()),
                pressure_eos_form=float(np.mean([p.total for p in probes])),
                sigma=float(sigma),
                sigma_hat=float(sh),
                coefficient=float(sh / s_ff),
                count=N,
                probe_count=probes[-1].count,
                probe_radius=self.probe_radii[k],
                dx=dx,
                pressure_drift=float(P[len(P) // 2:].mean() - P[: len(P) // 2].mean()) if len(P) >= 2 else math.nan,
                geometry=self.geometry,
            ))
        return points


def subset_snapshot(snapshot, keep: np.ndarray):
    """The particles of ``snapshot`` where ``keep`` is True (a :class:`~warpsph.Snapshot` copy)."""
    keep = np.asarray(keep, dtype=bool)
    fields = {}
    for f in dataclasses.fields(snapshot):
        v = getattr(snapshot, f.name)
        if isinstance(v, np.ndarray) and v.shape[:1] == keep.shape:
            v = v[keep]
        fields[f.name] = v
    return type(snapshot)(**fields)


def _nearest_centre_labels(positions, centres) -> np.ndarray:
    """Index of the nearest of ``centres`` for every particle (indexed by particle id)."""
    x = np.asarray(positions, dtype=np.float64)
    c = np.asarray(centres, dtype=np.float64)
    d2 = ((x[:, None, :] - c[None, :, :]) ** 2).sum(axis=2)
    return np.argmin(d2, axis=1)


def _sigma_for_scale(scale: float) -> float:
    # water_parameters takes a target sigma; the first-guess map is linear, so scaling the
    # target scales s_ff by the same factor.
    from .scene import WATER_SURFACE_TENSION

    if not (math.isfinite(scale) and scale > 0.0):
        raise ValueError(f"s_ff_scale = {scale!r}; it must be a finite number > 0")
    return WATER_SURFACE_TENSION * scale


def measure_contact_angle(*, ratio: float, initial_angle: float | None = None, trace: list | None = None, **kwargs) -> AnglePoint:
    """Static contact angle of one sessile droplet; see :func:`measure_contact_angles`."""
    traces = [] if trace is not None else None
    pt = measure_contact_angles(ratios=[ratio], initial_angles=[initial_angle], traces=traces, **kwargs)[0]
    if trace is not None:
        trace.extend((step, t, v[0]) for step, t, v in traces)
    return pt


def lowest_height_and_seepage(zeta: np.ndarray) -> tuple[float, int]:
    """Lowest of the heights ``zeta`` [m] above the wall plane that are >= 0, and how many are < 0.

    Fluid below the plane has seeped into the wall lattice; it says nothing of whether the droplet
    still touches the wall, so it is counted apart (``AnglePoint.in_wall``) and left out of the
    lowest height (``AnglePoint.lowest_height``; NaN when every particle is below the plane) and,
    in :func:`measure_contact_angles`, of the angle fits.
    """
    zeta = np.asarray(zeta, dtype=np.float64)
    above = zeta >= 0.0
    return (float(zeta[above].min()) if above.any() else math.nan), int(np.count_nonzero(~above))


def _checked_ratios(ratios: Sequence[float]) -> list[float]:
    """``ratios`` as floats; ValueError if there is none or one is not a finite number >= 0."""
    ratios = [float(q) for q in ratios]
    if not ratios:
        raise ValueError("ratios is empty; give at least one s_fs / s_ff")
    for q in ratios:
        if not (math.isfinite(q) and q >= 0.0):
            raise ValueError(f"ratio = {q!r}; s_fs / s_ff must be a finite number >= 0")
    return ratios


def check_calibration_inputs(radii, s_ff_scales, ratios, droplet_radius_over_dx, start_offsets) -> None:
    """ValueError for a value :func:`calibrate` would meet only after earlier stages ran (a bad ratio after
    the Laplace test, say): every input is checked before the first step."""
    for r in radii:
        if not (math.isfinite(r) and r > 0.0):
            raise ValueError(f"radius = {r!r} h; a Laplace droplet's radius must be a finite number > 0")
    for sc in s_ff_scales:
        _sigma_for_scale(sc)
    if ratios:
        _checked_ratios(ratios)
        if not (math.isfinite(droplet_radius_over_dx) and droplet_radius_over_dx > 0.0):
            raise ValueError(f"droplet_radius_over_dx = {droplet_radius_over_dx!r}; the sessile droplet's radius must "
                             "be a finite number > 0")
        if not start_offsets or not all(math.isfinite(o) for o in start_offsets):
            raise ValueError(f"start_offsets = {list(start_offsets)!r}; give at least one finite offset [degrees]")


def measure_contact_angles(
    *,
    ratios: Sequence[float],
    initial_angles: Sequence[float | None] | None = None,
    h_over_dx: float = 4.0,
    radius_over_dx: float = 10.0,
    dx: float = REFERENCE_DX,
    schedule: RelaxationSchedule = RelaxationSchedule(),
    device=None,
    traces: list | None = None,
    checkpoint: str | Path | None = None,
    checkpoint_every: int = 2000,
    **overrides,
) -> list[AnglePoint]:
    """Static contact angles of sessile droplets (g = 0) on a flat wall, s_fs / s_ff = ``ratios``.

    Droplet k has the volume of a sphere of radius ``radius_over_dx`` dx and starts as a cap of
    ``initial_angles[k]`` (``None``: the first-guess angle of its ratio, clipped to 25-155
    degrees). All droplets share one run: the wall is cut into tiles along x, one solid type
    (its own s_fs) per tile, each tile 2.8 times its droplet's initial footprint plus 2 h wide,
    so a droplet can spread to 1.4 times its footprint and stays > h from its neighbours. The
    box is periodic along x and y.

    Give ``schedule.settle_steps``: under the damping alone the contact line is overdamped and
    the droplet keeps its initial angle (measured at h = 3 dx: a 90-degree start stays at 90
    degrees for s_fs/s_ff = 0.3 and 0.7). Undamped the contact line moves within ~1 ms but the
    angle rings for several ms (ratio 0.3: a 90-degree start reached 142 degrees in 4000 steps, a
    150-degree start fell to 108 and was back at 120 after 8000), so check that starts from both
    sides agree. With ``traces`` (a list) and ``schedule.trace_every``, one entry
    (step, t, [(theta_cap, error, theta_2atan, lowest height, detached, in wall) per droplet]) is appended per trace
    point (the cap fit only in the window; during the settling theta_cap is 2 atan(H/a), which
    needs no neighbour search).

    ``checkpoint``: an HDF5 file that holds the state, the samples and the trace entries so far,
    written every ``checkpoint_every`` steps; a call that finds it continues from it (its
    parameters, ratios, starts, droplet size and schedule must be this call's, else
    :class:`warpsph.checkpoint.CheckpointError`) and returns the same points, and appends the
    same ``traces``, as a run with the same checkpoint settings that was never stopped. A run
    killed by a time limit loses at most ``checkpoint_every`` steps.
    """
    from .simulation import Simulation

    ratios = _checked_ratios(ratios)
    if initial_angles is None:
        initial_angles = [None] * len(ratios)
    if len(initial_angles) != len(ratios):
        raise ValueError(f"{len(initial_angles)} initial angles for {len(ratios)} ratios; give one per ratio (or None)")
    h = h_over_dx * dx
    V = 4.0 / 3.0 * math.pi * (radius_over_dx * dx) ** 3
    thetas = [float(np.clip(first_guess_contact_angle(q), 25.0, 155.0)) if a is None else float(a)
              for q, a in zip(ratios, initial_angles)]
    for a in thetas:
        if not (math.isfinite(a) and 0.0 < a <= 180.0):
            raise ValueError(f"initial angle {a!r} degrees; it must be in (0, 180]")
    caps = [cap_radius(V, t) for t in thetas]
    foots = [Rc * math.sin(math.radians(t)) if t < 90.0 else Rc for Rc, t in zip(caps, thetas)]
    widths = [2.8 * f + 2.0 * h for f in foots]
    edges = np.concatenate([[0.0], np.cumsum(widths)])
    side_y = max(widths)
    depth_probe = max(2.0 * h, h + dx)
    top = max(Rc * (1.0 - math.cos(math.radians(t))) for Rc, t in zip(caps, thetas))
    dom = lattice_domain(
        # 12 h of headroom: a non-wetting droplet can hop off the wall (g = 0) and must not leave the box
        dx, (0.0, 0.0, -depth_probe - 2.0 * dx), (edges[-1], side_y, max(top, 2.0 * radius_over_dx * dx) + 12.0 * h),
        periodic=(True, True, False),
    )
    params = water_parameters(
        dx,
        h_over_dx=h_over_dx,
        contact_angles={f"wall{k}": 90.0 for k in range(len(ratios))},
        gravity=0.0,
        domain=dom,
        relax_steps=schedule.relax_steps,
        ramp_steps=schedule.ramp_steps,
        relax_damping=schedule.relax_damping,
        anneal_steps=schedule.anneal_steps,
        anneal_speed=schedule.anneal_speed,
        quench_steps=schedule.quench_steps,
        **overrides,
    )
    s = np.array(params.interaction)
    for k, q in enumerate(ratios):
        s[0, 1 + k] = s[1 + k, 0] = q * s[0, 0]
    params = params.replace(interaction=tuple(map(tuple, s)))
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    tiles = edges[:-1] * (dom.size[0] / edges[-1])  # the periodic length was rounded to dx

    def tile_of(x, y):
        return 1 + np.clip(np.searchsorted(tiles, x, side="right") - 1, 0, len(ratios) - 1)

    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True), depth=wall_depth(params), mask=tile_of)
    scale = dom.size[0] / edges[-1]
    centres = [0.5 * (edges[k] + edges[k + 1]) * scale for k in range(len(ratios))]
    for xc, t in zip(centres, thetas):
        b.add_droplet(x=xc, y=0.5 * dom.size[1], volume_ul=V * 1e9, contact_angle=t)
    scene = b.build("sessile", t_end=1.0)
    sim = Simulation(scene.params, scene.particles, device=device)
    x0 = np.asarray(scene.particles.positions)
    fluid0 = np.isin(np.asarray(scene.particles.types), params.fluid_type_ids)
    label = np.where(fluid0, _nearest_centre_labels(x0[:, :1], [[c] for c in centres]), -1)
    counts = [int((label == k).sum()) for k in range(len(ratios))]

    # After relaxation the surface particles are pulled in to n ~ n0 (measured: n/n0 >= 0.97
    # everywhere), so the number-density criterion finds no surface; use the centroid offset.
    offset = 0.5 * analysis.centroid_offset_layer_depth(0.22, params.h)

    def droplet(snap, k):
        keep = (label[snap.ids] == k) | (np.asarray(snap.types) == 1 + k)
        return subset_snapshot(snap, keep)

    def settle_row(sub):
        # the droplet's wall plane, its body (liquid on or above the plane: liquid that seeped into
        # the wall is counted apart and kept out of the fits, whose centre of mass it would move) and
        # its trace row: (2 atan(H/a), NaN, 2 atan(H/a), lowest height, detached, in the wall)
        plane = analysis.wall_plane_from_solids(sub, params)
        fl = analysis.fluid_mask(sub, params)
        zeta = plane.height(np.asarray(sub.positions))
        body = fl & (zeta >= 0.0)
        low, inside = lowest_height_and_seepage(zeta[fl])
        gone = int(np.sum(np.asarray(sub.number_density)[fl] < 0.5 * params.number_density0))
        try:
            hr = analysis.contact_angle_height_radius(sub, params, wall=plane, mask=body).theta
        except ValueError:  # no particle in the contact layer (or none above the wall): the droplet lifted off
            hr = math.nan
        return plane, body, (hr, math.nan, hr, low, gone, inside)

    def quick(snap):
        return [settle_row(droplet(snap, k))[2] for k in range(len(ratios))]

    def measure(snap):
        out = []
        for k in range(len(ratios)):
            sub = droplet(snap, k)
            plane, body, row = settle_row(sub)
            surf = analysis.free_surface_mask(sub, params, method="centroid")
            cap = analysis.contact_angle_cap_fit(sub, params, wall=plane, surface=surf, radius_offset=offset, mask=body)
            out.append((cap.theta, cap.error, *row[2:]))
        return out

    key = {"ratios": ratios, "initial_angles": thetas, "radius_over_dx": float(radius_over_dx), "dx": float(dx),
           "h_over_dx": float(h_over_dx)}
    vals = np.array(_window(sim, schedule, measure, traces, settle_measure=quick, checkpoint=checkpoint,
                            checkpoint_every=checkpoint_every, run_key=key))  # [sample, droplet, 6]
    points = []
    for k, q in enumerate(ratios):
        v = vals[:, k, :]
        spread = float(v[:, 0].std(ddof=1)) if len(v) > 1 else 0.0
        points.append(AnglePoint(
            ratio=q,
            theta=float(v[:, 0].mean()),
            theta_error=float(math.hypot(spread, v[:, 1].mean())),
            theta_height_radius=float(v[:, 2].mean()),
            initial_angle=thetas[k],
            equivalent_radius=(3.0 * counts[k] * dx**3 / (4.0 * math.pi)) ** (1.0 / 3.0),
            count=counts[k],
            dx=dx,
            lowest_height=float(v[:, 3].mean()),
            detached=int(v[-1, 4]),
            in_wall=int(v[-1, 5]),
        ))
    return points


def calibrate(
    *,
    h_over_dx: float,
    radii: Sequence[float] = (),
    s_ff_scales: Sequence[float] = (1.0,),
    ratios: Sequence[float] = (),
    droplet_radius_over_dx: float = 10.0,
    start_offsets: Sequence[float] = (0.0,),
    schedule: RelaxationSchedule = RelaxationSchedule(),
    device=None,
    progress: Callable[[str], None] | None = None,
    traces: list | None = None,
    anneal_laplace: bool = False,
    laplace_noise: float = 0.0,
    laplace_equilibrate_steps: int = 3000,
    laplace_window_steps: int = 20000,
    laplace_geometry: str = "sphere",
    sessile_checkpoint: str | Path | None = None,
    **overrides,
) -> CalibrationTable:
    """Laplace points for every (radius / h, s_ff scale) and angle points for every ratio.

    All radii of one s_ff scale run as one batch (:func:`measure_laplace_batch`), all sessile
    droplets as another (:func:`measure_contact_angles`): one droplet per (ratio, start offset),
    started at the first-guess angle plus the offset [degrees] (clipped to 20-160), so
    ``start_offsets=(-30, 30)`` approaches each static angle from both sides. The schedule's anneal
    and quench (its last ``anneal_steps + quench_steps`` relaxation steps) apply to the sessile
    droplets, and to the Laplace droplets only with ``anneal_laplace``. ``traces``: see
    :func:`measure_contact_angles` (one entry per droplet, in that order).

    With ``laplace_noise`` = u0 / c > 0 the Laplace points come from :func:`measure_laplace_thermal`
    instead: the schedule's damped relaxation steps, then ``laplace_equilibrate_steps`` under
    Langevin noise at RMS speed u0 per component and a ``laplace_window_steps`` window under the
    same noise (sampled every window / 200 steps, blocks of 10 samples), so sigma is that of the
    liquid at this noise temperature. u0 / c fixed keeps m u0^2 / (s_ff h) fixed (c^2 scales with
    s_ff), so one u0 / c is one reduced temperature at every s_ff scale. ``laplace_geometry="cylinder"``
    measures liquid columns across a periodic length of 4 h instead of droplets (P = sigma / R; at
    R = 20 h 15 % of a droplet's particles per step, but a less precise sigma per step: see
    :func:`measure_laplace_batch`). ``sessile_checkpoint``: the sessile run's checkpoint file (see
    :func:`measure_contact_angles`; a resumed run continues from it).

    Args:
        radii: Free-droplet radii in units of h (model.md: 6-20).
        s_ff_scales: Multiples of the first-guess s_ff for water.
        ratios: s_fs / s_ff values (model.md: 0.1-1.2).
        droplet_radius_over_dx: Sessile droplet volume as an equivalent sphere radius [dx].
    """
    from .simulation import resolve_device

    dev = resolve_device(device)
    probe = water_parameters(REFERENCE_DX, h_over_dx=h_over_dx, gravity=0.0, **overrides)
    table = CalibrationTable(
        h_over_dx=float(h_over_dx),
        options=probe.options(),
        meta={
            "device": str(dev.alias) + (f" ({dev.name})" if dev.is_cuda else ""),
            "schedule": dataclasses.asdict(schedule),
            "dx_m": REFERENCE_DX,
            "sessile_equivalent_radius_dx": float(droplet_radius_over_dx),
            "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "warpsph": _version(),
            "sound_speed": "c_min (water_parameters)",
            "fluid": dataclasses.asdict(probe.types[0]),
        },
    )
    if laplace_geometry not in LAPLACE_GEOMETRIES:
        raise ValueError(f"laplace_geometry = {laplace_geometry!r}; choose one of {LAPLACE_GEOMETRIES}")
    check_calibration_inputs(radii, s_ff_scales, ratios, droplet_radius_over_dx, start_offsets)
    body = {"geometry": laplace_geometry, "column_length_over_h": 4.0} if laplace_geometry != "sphere" else {}
    if body and radii:
        table.meta["laplace_geometry"] = dict(body)
    if laplace_noise and anneal_laplace:
        raise ValueError("anneal_laplace and laplace_noise are exclusive: the constant-noise Laplace test has no anneal")
    damped = schedule.relax_steps - schedule.anneal_steps - schedule.quench_steps  # the relaxation before any anneal
    if laplace_noise and radii:
        # the Laplace droplets' own protocol (meta["schedule"]'s anneal and quench are the sessile droplets')
        thermal = {"mach": float(laplace_noise), "relax_steps": damped, "ramp_steps": schedule.ramp_steps,
                   "relax_damping": schedule.relax_damping, "equilibrate_steps": int(laplace_equilibrate_steps),
                   "window_steps": int(laplace_window_steps), "sample_every": max(1, int(laplace_window_steps) // 200),
                   "block": 10}
        table.meta["laplace_thermal"] = thermal
    for sc in s_ff_scales if radii else ():
        if laplace_noise:
            pts = measure_laplace_thermal(
                radii_over_h=radii, h_over_dx=h_over_dx, s_ff_scale=sc, device=dev,
                **{k: thermal[k] for k in ("mach", "relax_steps", "ramp_steps", "relax_damping", "equilibrate_steps",
                                           "window_steps", "sample_every", "block")}, **body, **overrides)
        else:
            # free droplets need no settling phase (no contact line): relax, then sample; and no anneal
            # unless asked (after a short one the probe pressure was no Laplace pressure: validation/REPORT.md)
            lap = dataclasses.replace(schedule, settle_steps=0, trace_every=0)
            if not anneal_laplace:
                lap = dataclasses.replace(lap, anneal_steps=0, anneal_speed=0.0, quench_steps=0, relax_steps=damped)
            pts = measure_laplace_batch(radii_over_h=radii, h_over_dx=h_over_dx, s_ff_scale=sc, schedule=lap,
                                        device=dev, **body, **overrides)
        table.laplace.extend(pts)
        for p in pts:
            if progress:
                progress(f"h/dx={h_over_dx:g} laplace R={p.radius_over_h:g}h s_ff x{sc:g}"
                         + (f" u0={laplace_noise:g}c" if laplace_noise else "")
                         + f": P={p.pressure:.4g}+-{p.pressure_error:.2g} Pa"
                         + (f" (drift {p.pressure_drift:+.2g})" if laplace_noise else "")
                         + f" sigma={p.sigma:.4g} N/m C={p.coefficient:.4g}")
    if ratios:
        qs = [q for q in ratios for _ in start_offsets]
        starts = [float(np.clip(first_guess_contact_angle(q) + o, 20.0, 160.0)) for q in ratios for o in start_offsets]
        table.meta["sessile_start_offsets_deg"] = [float(o) for o in start_offsets]
        pts = measure_contact_angles(ratios=qs, initial_angles=starts, h_over_dx=h_over_dx,
                                     radius_over_dx=droplet_radius_over_dx, schedule=schedule, device=dev,
                                     traces=traces, checkpoint=sessile_checkpoint, **overrides)
        table.angles.extend(pts)
        for a in pts:
            if progress:
                progress(f"h/dx={h_over_dx:g} ratio={a.ratio:g} from {a.initial_angle:.0f} deg: theta={a.theta:.2f}+-{a.theta_error:.2f} deg "
                         f"(2atan(H/a) {a.theta_height_radius:.2f})")
    return table


def _version() -> str:
    from . import __version__

    return __version__


# =============================================================================================
# inverse maps
# =============================================================================================


def _reduced_target(table: CalibrationTable, sigma: float, dx: float, params: Parameters | None) -> float:
    """sigma_hat = sigma / (n0^2 h^5) [N] of ``sigma`` [N/m] at spacing ``dx`` and the table's h/dx and kernel
    normalisation, after the checks both s_ff lookups share (``params``' options against the table's, Laplace
    points there, sigma finite and > 0)."""
    if params is not None:
        table.check_options(params)
    if not table.laplace:
        raise ValueError("the calibration table has no Laplace points; run warpsph calibrate with --radii")
    if not (math.isfinite(sigma) and sigma > 0.0):
        raise ValueError(f"sigma = {sigma!r} N/m; it must be a finite number > 0")
    norm = table.options.get("kernel_normalisation", "exact")
    return reduced_surface_tension(sigma, dx=dx, h_over_dx=table.h_over_dx, normalisation=norm)


def s_ff_for_sigma(table: CalibrationTable, sigma: float, *, dx: float, params: Parameters | None = None) -> float:
    """s_ff [N] that gives surface tension ``sigma`` [N/m] on a lattice of spacing ``dx`` [m].

    Piecewise-linear inverse interpolation of the table's s_ff(sigma_hat) points (sigma_hat =
    sigma / (n0^2 h^5), see the module docstring); ValueError outside their range. With
    ``params`` given, its model options are checked against the table's.
    """
    target = _reduced_target(table, sigma, dx, params)
    sh = np.array([p.sigma_hat for p in table.laplace])
    s = np.array([p.s_ff for p in table.laplace])
    # several radii at one s_ff: average them (the Laplace fit's points share s_ff)
    keys = np.unique(np.round(s, 12))
    s_u = np.array([s[np.isclose(s, k, rtol=1e-9)].mean() for k in keys])
    sh_u = np.array([sh[np.isclose(s, k, rtol=1e-9)].mean() for k in keys])
    if len(s_u) == 1:
        lo = sh_u[0]
        if math.isclose(target, lo, rel_tol=1e-9):
            return float(s_u[0])
        raise ValueError(
            f"sigma = {sigma!r} N/m at dx = {dx!r} m is sigma_hat = {target:.4g} N; the table holds a single "
            f"s_ff point (sigma_hat = {lo:.4g} N); s_ff_by_coefficient extrapolates by sigma proportional to s_ff"
        )
    return float(_inverse(sh_u, s_u, target, "sigma_hat [N]", f"sigma = {sigma!r} N/m at dx = {dx!r} m"))


def s_ff_by_coefficient(table: CalibrationTable, sigma: float, *, dx: float, params: Parameters | None = None) -> float:
    """s_ff [N] = sigma / (C n0^2 h^5) for surface tension ``sigma`` [N/m] at spacing ``dx`` [m], C the table's
    mean :attr:`CalibrationTable.sigma_coefficient`.

    An extrapolation, where :func:`s_ff_for_sigma` interpolates: it takes sigma proportional to s_ff at the
    table's h/dx and noise temperature (measured at h/dx = 3, u0 = 0.02 c over s_ff x 0.5-2: C within 10 %,
    validation/REPORT.md), so it also serves the tables of one s_ff, and its error is at least the scatter
    of C over the table's radii (``sigma_coefficient_scatter`` / ``sigma_coefficient``). With ``params``
    given, its model options are checked against the table's.
    """
    return float(_reduced_target(table, sigma, dx, params) / table.sigma_coefficient)


def angle_for_ratio(table: CalibrationTable, ratio: float) -> float:
    """theta [degrees] at s_fs / s_ff = ``ratio`` by linear interpolation (ValueError outside)."""
    r, t = _angle_curve(table)
    if not (r[0] - 1e-12 <= ratio <= r[-1] + 1e-12):
        raise ValueError(f"ratio = {ratio!r} is outside the table's range [{r[0]:.4g}, {r[-1]:.4g}]")
    return float(np.interp(ratio, r, t))


#: two starts of one ratio whose window angles lie farther apart than this [degrees] hold no
#: established static angle (issue 5's convergence tolerance)
START_SPREAD_TOL = 5.0


class UnsettledAngleWarning(UserWarning):
    """An inverse map used a ratio whose droplets, started from both sides, ended apart."""


def start_spread(table: CalibrationTable) -> dict[float, float]:
    """Per ratio with a contact angle: highest minus lowest window angle over its starts
    [degrees] (0 for a ratio measured from one start). Ratios where a droplet left the wall
    are left out, as in :func:`ratio_for_angle`."""
    out: dict[float, float] = {}
    for r, pts in _angles_by_ratio(table).items():
        th = [a.theta for a in pts]
        out[r] = max(th) - min(th)
    return out


def unsettled_ratios(table: CalibrationTable) -> dict[float, float]:
    """The ratios of :func:`start_spread` whose starts ended more than ``START_SPREAD_TOL``
    degrees apart, with that spread [degrees]: no established static angle there."""
    return {r: d for r, d in start_spread(table).items() if d > START_SPREAD_TOL}


def ratio_bracket_for_angle(table: CalibrationTable, theta: float) -> tuple[float, float]:
    """The s_fs / s_ff that give ``theta`` [degrees] by the low starts alone and by the high
    starts alone, as (smaller, larger).

    Each ratio's droplet started below its static angle (lowest ``initial_angle``) gives one
    curve theta_low(ratio), the one started above it (highest) another; each is made monotone
    and inverted like :func:`ratio_for_angle`. Where the starts agree the two ratios agree;
    where they ended apart (a frozen or still-swinging droplet) the interval is the range of
    ratios the measurement leaves open. ValueError where ``theta`` is outside either curve.
    """
    groups = _angles_by_ratio(table)
    r = np.array(sorted(groups))
    out = []
    for pick in (min, max):
        t = np.array([pick(groups[v], key=lambda a: a.initial_angle).theta for v in r])
        out.append(_inverse(_pool_decreasing(t), r, float(theta), "theta [degrees]", f"theta = {theta!r} degrees"))
    return (min(out), max(out))


def ratio_for_angle(table: CalibrationTable, theta: float) -> float:
    """s_fs / s_ff that gives static contact angle ``theta`` [degrees] (inverse interpolation).

    The measured theta(ratio), the mean of each ratio's starts, is made monotone
    (non-increasing, pooled adjacent violators) first; ValueError outside the measured angle
    range. Warns (:class:`UnsettledAngleWarning`) where a ratio next to the answer had starts
    more than ``START_SPREAD_TOL`` degrees apart: its mean is no established static angle, and
    :func:`ratio_bracket_for_angle` gives the ratios the two starts alone would give.
    """
    r, t = _angle_curve(table)
    x = float(_inverse(t, r, float(theta), "theta [degrees]", f"theta = {theta!r} degrees"))
    spread = unsettled_ratios(table)
    near = sorted({float(r[r <= x + 1e-12].max()), float(r[r >= x - 1e-12].min())})
    wide = [v for v in near if v in spread]
    if wide:
        try:
            lo, hi = ratio_bracket_for_angle(table, theta)
            by_start = f"; by the low and the high starts alone the ratio is {lo:.3g}-{hi:.3g}"
        except ValueError:
            by_start = "; one of the starts' curves does not reach this angle"
        warnings.warn(
            f"theta = {theta:g} degrees maps to s_fs/s_ff = {x:.3g} next to ratio(s) "
            + ", ".join(f"{v:g} (starts {spread[v]:.1f} degrees apart)" for v in wide)
            + f", more than {START_SPREAD_TOL:g} degrees: no established static angle there{by_start}",
            UnsettledAngleWarning, stacklevel=2)
    return x


def s_fs_for_angle(table: CalibrationTable, theta: float, s_ff: float, *, params: Parameters | None = None) -> float:
    """s_fs [N] = ratio_for_angle(table, theta) * s_ff [N]."""
    if params is not None:
        table.check_options(params)
    return ratio_for_angle(table, theta) * float(s_ff)


def _angles_by_ratio(table: CalibrationTable) -> dict[float, list[AnglePoint]]:
    """The points with a contact angle, by ratio (rounded to 12 digits). A ratio where a droplet
    left the wall has no contact angle (the report drops it too: its other start alone would bias
    it)."""
    if len(table.angles) < 2:
        raise ValueError("the calibration table has fewer than 2 contact-angle points; run warpsph calibrate with --ratios")
    gone = {round(a.ratio, 12) for a in table.angles if a.lifted_off}
    groups: dict[float, list[AnglePoint]] = {}
    for a in table.angles:
        if math.isfinite(a.theta) and round(a.ratio, 12) not in gone:
            groups.setdefault(float(round(a.ratio, 12)), []).append(a)
    if len(groups) < 2:
        raise ValueError("the calibration table has fewer than 2 distinct ratios with a contact angle")
    return groups


def _angle_curve(table: CalibrationTable) -> tuple[np.ndarray, np.ndarray]:
    """Ratios and the monotone mean angle of each ratio's starts."""
    groups = _angles_by_ratio(table)
    r = np.array(sorted(groups))
    t = np.array([np.mean([a.theta for a in groups[v]]) for v in r])
    return r, _pool_decreasing(t)


def _pool_decreasing(y: np.ndarray) -> np.ndarray:
    """Least-squares non-increasing fit to y (pool adjacent violators)."""
    blocks = [[float(v), 1] for v in y]
    out: list[list[float]] = []
    for b in blocks:
        out.append(b)
        while len(out) > 1 and out[-2][0] < out[-1][0]:
            v2, n2 = out.pop()
            v1, n1 = out.pop()
            out.append([(v1 * n1 + v2 * n2) / (n1 + n2), n1 + n2])
    return np.concatenate([np.full(int(n), v) for v, n in out])


def _inverse(y: np.ndarray, x: np.ndarray, target: float, what: str, asked: str) -> float:
    """x where the monotone piecewise-linear y(x) equals target; ties collapse to their mean x."""
    if not math.isfinite(target):
        raise ValueError(f"{asked}: not a finite value")
    ys, xs = [], []
    for v in np.unique(y):
        ys.append(float(v))
        xs.append(float(x[y == v].mean()))
    ys_a, xs_a = np.array(ys), np.array(xs)
    lo, hi = ys_a[0], ys_a[-1]
    tol = 1e-12 * max(abs(lo), abs(hi), 1e-300)
    if not (lo - tol <= target <= hi + tol):
        raise ValueError(f"{asked} is {what} = {target:.6g}, outside the table's range [{lo:.6g}, {hi:.6g}]")
    return float(np.interp(target, ys_a, xs_a))


# =============================================================================================
# plot
# =============================================================================================


def plot_tables(tables: Sequence[CalibrationTable], path: str | Path) -> Path:
    """theta(s_fs / s_ff) per h/dx with the Young-Dupre first guess, and C per Laplace point."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    q = np.linspace(0.0, 1.0, 200)
    a1.plot(q, [first_guess_contact_angle(v) for v in q], "k--", lw=1, label="Young-Dupre: cos theta = 2 s_fs/s_ff - 1")
    for t in tables:
        if t.angles:
            r = [a.ratio for a in t.angles]
            a1.errorbar(r, [a.theta for a in t.angles], yerr=[a.theta_error for a in t.angles], marker="o",
                        capsize=3, label=f"h/dx = {t.h_over_dx:g} (cap fit)")
    a1.set_xlabel("s_fs / s_ff [-]")
    a1.set_ylabel("static contact angle theta [degrees]")
    a1.set_ylim(0, 180)
    a1.legend(fontsize=8)
    a1.set_title("Sessile droplets, g = 0")
    for t in tables:
        if t.laplace:
            a2.errorbar([p.radius / (t.h_over_dx * p.dx) for p in t.laplace], [p.coefficient for p in t.laplace],
                        yerr=[abs(p.coefficient) * p.pressure_error / abs(p.pressure) if p.pressure else 0.0 for p in t.laplace],
                        marker="s", ls="none", capsize=3, label=f"h/dx = {t.h_over_dx:g}")
    a2.axhline(0.0424, color="k", ls="--", lw=1, label="Kirkwood-Buff 0.0424")
    a2.axhline(0.0424 / 3.0, color="gray", ls=":", lw=1, label="first guess 0.0424 / 3")
    a2.set_xlabel("droplet radius R / h [-]")
    a2.set_ylabel("C = sigma / (s_ff n0^2 h^5) [-]")
    a2.set_ylim(bottom=0.0)
    a2.set_title("Laplace test, g = 0")
    a2.legend(fontsize=8)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
