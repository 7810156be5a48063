"""What a run ended with (warpsph.summary): the measurements apply only where they mean something, and say why
not elsewhere; frames of the relaxation do not count."""

from __future__ import annotations

import math

import numpy as np
import pytest

import warpsph as ws
from warpsph import summary
from warpsph.output import VTKHDFWriter, read_vtkhdf

DX = 1.0e-4  # m
N = 24  # lattice columns per side


def params(relax_steps=0):
    return ws.Parameters(
        dx=DX, h=3 * DX, sound_speed=1.0, relax_steps=relax_steps,
        types=(ws.FluidType("water"), ws.SolidType("wall")),
        interaction=((0.0, 0.0), (0.0, 0.0)),
        domain=ws.Domain((0.0, 0.0, -4 * DX), (N * DX, N * DX, 30 * DX), periodic=(True, True, False)),
    )


def lattice(nx, ny, nz, z0=0.0, x0=0.0, y0=0.0):
    g = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"), -1).reshape(-1, 3)
    return (g + 0.5) * DX + np.array([x0, y0, z0])


def write_run(path, fluid, solid, *, frames=3, u=(0.01, 0.0, 0.0), relax_steps=0, steps=None):
    x = np.vstack([solid, fluid])
    types = np.r_[np.ones(len(solid), np.int32), np.zeros(len(fluid), np.int32)]
    v = np.zeros_like(x)
    v[len(solid):] = u
    n = len(x)
    with VTKHDFWriter(path, params(relax_steps), solids="every_frame") as w:
        for k in range(frames):
            w.write(ws.Snapshot(time=1e-4 * k, step=(steps or list(range(frames)))[k], dt=1e-6, positions=x, velocities=v,
                                types=types, ids=np.arange(n), density=np.full(n, 1000.0), pressure=np.zeros(n),
                                number_density=np.full(n, 1.0 / DX**3)))
    return path


def floor(layers=3):
    return lattice(N, N, layers, z0=-layers * DX)


def droplet(radius=6):
    x = lattice(N, N, radius + 1)
    c = np.array([N * DX / 2, N * DX / 2, 0.0])
    return x[np.linalg.norm(x - c, axis=1) <= radius * DX]


def test_a_droplet_on_a_wall_gets_every_measurement(tmp_path):
    row = summary.summarize_run(write_run(tmp_path / "drop.vtkhdf", droplet(), floor(), frames=16))
    assert row["n_frames"] == 16 and row["t_last"] == pytest.approx(15e-4)
    assert row["u_x"] == pytest.approx(0.01) and row["u_terminal"] == pytest.approx(0.01) and row["plateau"] == "yes"
    assert 80.0 < row["theta"] < 100.0  # a half ball on the wall
    assert row["width"] == pytest.approx(13 * DX, abs=1.5 * DX) and row["note"] == ""
    assert row["nn_dx"] == pytest.approx(1.0)  # still the lattice


@pytest.mark.parametrize("case, note", [
    ("film", "spans the periodic box along x (a film)"),
    ("aperture", "walls above the liquid too"),
    ("no_wall", "no wall"),
    ("relaxing", "still relaxing"),
    ("rough", "rough wall"),
])
def test_measurements_that_do_not_apply_are_blank_with_the_reason(tmp_path, case, note):
    fluid, solid, kw = droplet(), floor(), {}
    if case == "film":
        fluid = lattice(N, N, 2)
    elif case == "aperture":
        solid = np.vstack([solid, lattice(N, N, 2, z0=12 * DX)])
    elif case == "no_wall":
        solid = np.empty((0, 3))
    elif case == "relaxing":
        kw = {"relax_steps": 100, "steps": [0, 10, 20]}
    elif case == "rough":
        solid = np.vstack([solid, lattice(2, 2, 3, x0=0.0, y0=0.0)])  # a 3-layer bump in one corner
    row = summary.summarize_run(write_run(tmp_path / "run.vtkhdf", fluid, solid, **kw))
    assert note in row["note"]
    if case != "rough":
        assert math.isnan(row["theta"]) and math.isnan(row["width"])
    if case == "relaxing":
        assert row["n_frames"] == 0 and math.isnan(row["u_x"])


def test_frames_from_one_opening_match_frame_by_frame(tmp_path):
    run = read_vtkhdf(write_run(tmp_path / "drop.vtkhdf", droplet(), floor(), frames=4))
    together = list(run.frames([3, 0, -1]))
    for snap, k in zip(together, (3, 0, -1)):
        one = run.frame(k)
        assert snap.step == one.step and np.array_equal(snap.positions, one.positions)
    assert [s.step for s in run] == [0, 1, 2, 3]
    with pytest.raises(IndexError, match="frame 4 of .* holds 4 frames"):
        list(run.frames([0, 4]))


@pytest.mark.parametrize("text, message", [
    ("{not json", "is not a sweep table"),
    ('["a", "list"]', "is not a sweep table"),
    ('{"table": []}', "has no list 'runs'"),
    ('{"runs": [{"folder": "a", "options": {}}]}', "run 1 lacks 'status', 'outcome'"),
    ('{"runs": [{"folder": "a", "options": [1], "status": 0, "outcome": ""}]}', "run 1's 'options' is not an object"),
])
def test_a_sweep_table_that_is_not_warpsphs_is_an_error_naming_it(tmp_path, text, message):
    (tmp_path / "sweep.json").write_text(text)
    with pytest.raises(ValueError, match=message):
        summary.summarize(tmp_path)
