"""Runner and command line (warpsph.runner, warpsph.cli, warpsph.progress)."""

import io
import json
import logging
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import h5py
import numpy as np
import pytest

import warpsph as ws
from warpsph import cli, runner, sweep
from warpsph.checkpoint import read_checkpoint
from warpsph.progress import Progress, progress_mode

needs_engine = pytest.mark.skipif(not hasattr(ws, "Simulation"), reason="warpsph.Simulation is not there yet")


def _run_device():
    import warp as wp

    wp.init()
    return "cpu" if wp.is_cpu_available() else "cuda"  # the GPU host has no CPU compiler


DEVICE = _run_device()
try:
    from pxr import Usd, UsdGeom
except ImportError:  # the GPU host has no usd-core
    Usd = None
FORMATS = ("usd", "hdf5") if Usd is not None else ("hdf5",)

SCENE = textwrap.dedent(
    '''
    """Tiny test scene: a viscous water block with surface tension on a wall slab."""
    import numpy as np
    import warpsph as ws
    from warpsph.scene import Scene

    DX = 1.0e-4


    def box(nx, ny, nz, origin):
        g = [(np.arange(m) + 0.5) * DX for m in (nx, ny, nz)]
        X, Y, Z = np.meshgrid(*g, indexing="ij")
        return np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1) + np.asarray(origin)


    def build(resolution: float = 1.0, sound_speed: float = 6.0, **options):
        n = max(2, int(round(4 * resolution)))
        s = 1e-7
        p = ws.Parameters(
            dx=DX, h=3 * DX, sound_speed=sound_speed,
            types=(ws.FluidType("water"), ws.SolidType("wall")),
            interaction=((s, 0.5 * s), (0.5 * s, 0.0)),
            domain=ws.Domain((-6 * DX, -6 * DX, -5 * DX), (14 * DX, 14 * DX, 16 * DX)),
            ramp_steps=10, reorder_interval=5,
        )
        ps = ws.ParticleSet()
        ps.add(box(8, 8, 3, (-2 * DX, -2 * DX, -3 * DX)), type=1)
        ps.add(box(n, n, n, (0.0, 0.0, 0.0)), type=0, velocities=(0.02, 0.0, -0.01))
        return Scene(name="tiny", params=p, particles=ps, info={"note": "test"}, t_end=2.0e-4, frames=4)


    if __name__ == "__main__":
        from warpsph.runner import main_for_scene

        main_for_scene(build)
    '''
)


@pytest.fixture
def scene_file(tmp_path):
    path = tmp_path / "tiny.py"
    path.write_text(SCENE)
    return path


@pytest.fixture
def build(scene_file):
    return cli.load_scene_build(scene_file)


def env_with_repo():
    here = Path(__file__).resolve().parent
    return {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(here.parent), os.environ.get("PYTHONPATH", "")]),
        "CI": "true",
    }


def vtkhdf_frames(path):
    with h5py.File(path, "r") as f:
        st = f["VTKHDF/Steps"]
        out = []
        for k in range(int(st.attrs["NSteps"])):
            o, n = int(st["PointOffsets"][k]), int(f["VTKHDF/NumberOfPoints"][k])
            out.append((float(st["Values"][k]), f["VTKHDF/Points"][o : o + n], f["VTKHDF/PointData/Velocity"][o : o + n]))
        return out


def usd_frames(path):
    stage = Usd.Stage.Open(str(path))
    water = UsdGeom.Points(stage.GetPrimAtPath("/World/Fluids/water"))
    times = water.GetPointsAttr().GetTimeSamples()
    assert water.GetVelocitiesAttr().GetTimeSamples() == times
    return [np.asarray(water.GetPointsAttr().Get(t)) for t in times]


# -- progress -------------------------------------------------------------------------------


class FakeTTY(io.StringIO):
    def isatty(self):
        return True


def test_progress_logs_every_tenth_when_not_a_terminal(monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    s = io.StringIO()
    assert progress_mode(s) == "log"
    p = Progress(2.0, start=0.0, stream=s)
    for k in range(41):
        p.update(time=0.05 * k, step=10 * k)
    p.close()
    lines = s.getvalue().splitlines()
    assert len(lines) == 10
    assert "\r" not in s.getvalue()
    assert lines[0].lstrip().startswith("10.0%") and lines[-1].lstrip().startswith("100.0%")
    assert "steps/s" in lines[-1] and "ETA" in lines[-1]


def test_progress_bar_on_a_terminal_and_quiet_in_ci(monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    tty = FakeTTY()
    assert progress_mode(tty) == "bar"
    assert progress_mode(tty, enabled=False) == "off"
    monkeypatch.setenv("CI", "true")
    assert progress_mode(tty) == "log"
    monkeypatch.delenv("CI")
    p = Progress(100, by_steps=True, stream=tty, label="drop")
    log = logging.getLogger("warpsph.test_progress")
    handler = logging.StreamHandler(tty)
    log.addHandler(handler)
    log.propagate = False
    try:
        with p.redirect_logging(log):
            p.update(time=1e-3, step=50)
            log.warning("a message in the middle")
            p.update(time=2e-3, step=100)
    finally:
        log.removeHandler(handler)
    p.close()
    out = tty.getvalue()
    assert "[" in out and "ETA" in out and "drop:" in out and "100.0%" in out
    # the message sits on a cleared line of its own and the bar is drawn again after it
    before, after = out.split("a message in the middle\n")
    assert before.endswith("\r\x1b[K")
    assert after.startswith("\r\x1b[K[")
    assert handler.stream is tty


# -- runner ---------------------------------------------------------------------------------


@needs_engine
def test_run_scene_writes_frames_checkpoint_and_summary(build, tmp_path, capsys):
    scene = build()
    res = runner.run_scene(scene, device=DEVICE, out=tmp_path / "out", formats=FORMATS, progress=False)
    assert res.frames_written == 5 and res.error is None
    assert res.particle_count == len(scene.particles) and res.fluid_count == 64
    assert res.time_end >= scene.t_end and res.steps > 5
    frames = vtkhdf_frames(tmp_path / "out" / "tiny.vtkhdf")
    assert len(frames) == 5
    times = [t for t, _, _ in frames]
    assert times[0] == 0.0
    # each frame lands on the first step at or after its target (t_end / 4 apart)
    for j, t in enumerate(times):
        assert j * scene.t_end / 4 <= t < j * scene.t_end / 4 + 5e-5
    assert all(len(x) == 64 for _, x, _ in frames)
    assert (tmp_path / "out" / "tiny_walls.vtkhdf").exists()
    if Usd is not None:
        pts = usd_frames(tmp_path / "out" / "tiny.usdc")
        assert len(pts) == 5
        for (_, x, _), p in zip(frames, pts):
            np.testing.assert_array_equal(np.sort(x, axis=0), np.sort(p, axis=0))
    _, snap = read_checkpoint(res.checkpoint, params=scene.params)
    assert snap.step == res.step_end and snap.extra["metadata"]["frame"] == 4
    out = capsys.readouterr().out
    for word in ("tiny finished", "particles", "256 (64 fluid)", "steps", "wall time", "tiny.vtkhdf", "checkpoint"):
        assert word in out


@needs_engine
def test_blow_up_keeps_frames_and_resume_reproduces_the_run(build, tmp_path, monkeypatch, capsys):
    scene = build()
    ref = runner.run_scene(scene, device=DEVICE, out=tmp_path / "ref", formats=FORMATS, progress=False)

    target3 = 3 * scene.t_end / 4
    real_run = ws.Simulation.run

    def exploding_run(self, **kw):
        if kw.get("t_end", 0.0) > 2.5 * scene.t_end / 4:
            raise ws.SimulationError("blow-up (simulated)", step=self.step_count, time=self.time, particle_id=3)
        return real_run(self, **kw)

    monkeypatch.setattr(ws.Simulation, "run", exploding_run)
    with pytest.raises(ws.SimulationError, match="simulated"):
        runner.run_scene(scene, device=DEVICE, out=tmp_path / "run", formats=FORMATS, checkpoint_every=2, progress=False)
    assert "STOPPED" in capsys.readouterr().out
    # what was written before the blow-up is closed and readable: frames 0, 1, 2
    frames = vtkhdf_frames(tmp_path / "run" / "tiny.vtkhdf")
    assert len(frames) == 3 and frames[-1][0] < target3
    if Usd is not None:
        assert len(usd_frames(tmp_path / "run" / "tiny.usdc")) == 3
    _, snap = read_checkpoint(tmp_path / "run" / "tiny.checkpoint.h5")
    assert snap.extra["metadata"]["frame"] == 2

    monkeypatch.setattr(ws.Simulation, "run", real_run)
    res = runner.run_scene(
        scene, device=DEVICE, out=tmp_path / "run", formats=FORMATS, resume=tmp_path / "run" / "tiny.checkpoint.h5",
        progress=False,
    )
    assert res.frames_written == 2 and res.step_end == ref.step_end
    # the resumed output equals the uninterrupted run's, bit for bit
    got, want = vtkhdf_frames(tmp_path / "run" / "tiny.vtkhdf"), vtkhdf_frames(tmp_path / "ref" / "tiny.vtkhdf")
    assert len(got) == len(want) == 5
    for (t1, x1, v1), (t2, x2, v2) in zip(got, want):
        assert t1 == t2
        np.testing.assert_array_equal(x1, x2)
        np.testing.assert_array_equal(v1, v2)
    if Usd is not None:
        for a, b in zip(usd_frames(tmp_path / "run" / "tiny.usdc"), usd_frames(tmp_path / "ref" / "tiny.usdc")):
            np.testing.assert_array_equal(a, b)


@needs_engine
def test_resume_refuses_other_parameters_and_bad_checkpoints(build, tmp_path, scene_file, capsys):
    scene = build()
    out = tmp_path / "out"
    runner.run_scene(scene, device=DEVICE, out=out, steps=4, frames=1, formats=("hdf5",), progress=False)
    ckpt = out / "tiny.checkpoint.h5"
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    with pytest.raises(ValueError, match=r"sound_speed: 6.0 != 7.0"):
        runner.run_scene(build(sound_speed=7.0), device=DEVICE, out=out, resume=ckpt, formats=("hdf5",), progress=False)
    junk = tmp_path / "junk.h5"
    junk.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 64)
    code = cli.main(["run", str(scene_file), "--device", DEVICE, "--out", str(out), "--resume", str(junk), "--format", "hdf5"])
    assert code == 2
    assert "truncated or damaged" in capsys.readouterr().err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before  # no earlier output lost


@needs_engine
def test_a_runs_vtkhdf_reads_back_as_its_snapshots(build, tmp_path):
    from warpsph.output import read_vtkhdf

    scene = build()
    res = runner.run_scene(scene, device=DEVICE, out=tmp_path, steps=6, frames=3, formats=("hdf5",), progress=False)
    run = read_vtkhdf(tmp_path / "tiny.vtkhdf")
    assert run.params.to_dict() == scene.params.to_dict() and run.info["note"] == "test"
    assert list(run.steps) == [0, 2, 4, 6] and run.times[0] == 0.0
    last = run.frame(-1)
    _, snap = read_checkpoint(res.checkpoint)
    assert last.step == snap.step == 6 and last.time == snap.time
    order = np.argsort(snap.ids)  # a checkpoint keeps the device order
    for name in ("positions", "velocities", "types", "ids", "pressure"):
        want = np.asarray(getattr(snap, name))[order].astype(getattr(last, name).dtype)
        np.testing.assert_array_equal(getattr(last, name), want, err_msg=name)
    u = ws.analysis.centre_of_mass_velocity(last, run.params)
    np.testing.assert_allclose(u, ws.analysis.centre_of_mass_velocity(snap, scene.params), rtol=1e-6)


@needs_engine
def test_steps_runs_and_the_usda_format(build, tmp_path):
    if Usd is None:
        pytest.skip("usd-core (pxr) is not installed")
    res = runner.run_scene(build(), device=DEVICE, out=tmp_path, steps=6, frames=3, formats="usda", progress=False)
    assert res.steps == 6 and res.frames_written == 4
    root = tmp_path / "tiny.usda"
    assert root.read_text().startswith("#usda")
    stage = Usd.Stage.Open(str(root))
    assert stage.GetEndTimeCode() == 3.0
    steps = [stage.GetPrimAtPath("/World/Fluids").GetAttribute("warpsph:step").Get(k) for k in range(4)]
    assert steps == [0, 2, 4, 6]


def test_unwritable_output_directory_is_refused_before_the_run(build, tmp_path, scene_file, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("a file, not a directory")
    with pytest.raises(PermissionError, match="output directory"):
        runner.run_scene(build(), out=blocker / "out", formats=FORMATS, progress=False)
    code = cli.main(["run", str(scene_file), "--out", str(blocker / "out"), "--steps", "2", "--format", "hdf5"])
    assert code == 2
    assert "output directory" in capsys.readouterr().err
    assert blocker.read_text() == "a file, not a directory"


def test_bad_arguments(build, tmp_path, scene_file, capsys):
    with pytest.raises(ValueError, match="unknown output format 'vtk'"):
        runner.parse_formats("usd,vtk")
    assert runner.parse_formats("usd, hdf5,usd") == ("usd", "hdf5")
    with pytest.raises(ValueError, match="not both"):
        runner.run_scene(build(), out=tmp_path, t_end=1.0, steps=3, formats=FORMATS)
    assert cli.main(["run", str(tmp_path / "missing.py")]) == 2
    assert "does not exist" in capsys.readouterr().err
    empty = tmp_path / "empty.py"
    empty.write_text("x = 1\n")
    assert cli.main(["run", str(empty)]) == 2
    assert "defines no build" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        cli.main(["run", str(scene_file), "--steps", "3", "--t-end", "1.0"])
    assert e.value.code == 2


@needs_engine
def test_sweep_runs_every_combination_into_its_own_folder(scene_file, tmp_path, capsys):
    out = tmp_path / "sweep"
    code = cli.main(["run", str(scene_file), "--device", DEVICE, "--out", str(out), "--steps", "2", "--frames", "1",
                     "--format", "hdf5", "--no-progress", "--sweep", "sound_speed=6,7.5"])
    assert code == 0
    table = json.loads((out / "sweep.json").read_text())
    assert table["swept"] == ["sound_speed"] and table["steps"] == 2
    assert [(r["folder"], r["options"], r["status"]) for r in table["runs"]] == [
        ("sound_speed-6", {"resolution": 1.0, "sound_speed": 6}, 0),
        ("sound_speed-7.5", {"resolution": 1.0, "sound_speed": 7.5}, 0)]
    for r in table["runs"]:
        params, snap = read_checkpoint(out / r["folder"] / "tiny.checkpoint.h5")
        assert params.sound_speed == r["options"]["sound_speed"] and snap.step == 2
        assert len(vtkhdf_frames(out / r["folder"] / "tiny.vtkhdf")) == 2
    assert "sweep done: 2 of 2 runs finished" in capsys.readouterr().out
    # the same folder again: refused without --resume-sweep; with it, finished runs are skipped and a run that was
    # stopped continues from its own checkpoint
    again = ["run", str(scene_file), "--device", DEVICE, "--out", str(out), "--steps", "2", "--frames", "1",
             "--format", "hdf5", "--no-progress", "--sweep", "sound_speed=6,7.5"]
    assert cli.main(again) == 2 and "holds a sweep already" in capsys.readouterr().err
    assert cli.main([*again[:-1], "sound_speed=6,8", "--resume-sweep"]) == 2 and "records another sweep" in capsys.readouterr().err
    first = (out / "sound_speed-6" / "tiny.vtkhdf").stat().st_mtime_ns
    table["runs"][1].update(status=None, outcome="running (or stopped while running)")
    (out / "sweep.json").write_text(json.dumps(table))
    assert cli.main([*again, "--resume-sweep"]) == 0
    printed = capsys.readouterr().out
    assert "sound_speed-6 finished" in printed and "resuming from" in printed
    assert (out / "sound_speed-6" / "tiny.vtkhdf").stat().st_mtime_ns == first  # not run again
    assert [r["status"] for r in json.loads((out / "sweep.json").read_text())["runs"]] == [0, 0]
    assert len(vtkhdf_frames(out / "sound_speed-7.5" / "tiny.vtkhdf")) == 2
    # a run that cannot be built is recorded and the sweep goes on
    code = cli.main(["run", str(scene_file), "--device", DEVICE, "--out", str(tmp_path / "bad"), "--steps", "2",
                     "--frames", "1", "--format", "hdf5", "--no-progress", "--sweep", "sound_speed=-1,6"])
    table = json.loads((tmp_path / "bad" / "sweep.json").read_text())
    assert code == 2 and [r["status"] for r in table["runs"]] == [2, 0]
    assert table["runs"][0]["outcome"].startswith("not built:") and "sound_speed" in table["runs"][0]["outcome"]
    assert (tmp_path / "bad" / "sound_speed-6" / "tiny.vtkhdf").exists()
    # any exception of a run's build is recorded, and the sweep goes on
    boom = tmp_path / "boom.py"
    boom.write_text(SCENE.replace("def build(resolution: float = 1.0, sound_speed: float = 6.0, **options):",
                                  "def build(resolution: float = 1.0, sound_speed: float = 6.0, boom=0, **options):\n"
                                  "    if boom:\n        raise ZeroDivisionError('boom')"))
    code = cli.main(["run", str(boom), "--device", DEVICE, "--out", str(tmp_path / "boom"), "--steps", "2",
                     "--frames", "1", "--format", "hdf5", "--no-progress", "--sweep", "boom=1,0"])
    table = json.loads((tmp_path / "boom" / "sweep.json").read_text())
    assert code == 2 and [(r["status"], r["outcome"]) for r in table["runs"]] == [
        (2, "error: ZeroDivisionError: boom"), (0, "finished")]


@needs_engine
def test_summarize_a_sweep(scene_file, tmp_path, capsys):
    from warpsph import summary
    from warpsph.output import read_vtkhdf

    out = tmp_path / "study"
    assert cli.main(["run", str(scene_file), "--device", DEVICE, "--out", str(out), "--steps", "32", "--frames", "16",
                     "--format", "hdf5", "--no-progress", "--sweep", "sound_speed=-1,6,7"]) == 2  # -1: not built
    capsys.readouterr()
    rows = summary.summarize(out)
    assert [(r["folder"], r["status"]) for r in rows] == [("sound_speed--1", 2), ("sound_speed-6", 0), ("sound_speed-7", 0)]
    assert rows[0]["note"].startswith("not built") and "u_x" not in rows[0]
    for r in rows[1:]:
        run = read_vtkhdf(out / r["folder"] / "tiny.vtkhdf")
        frames = [s for s in run if s.step >= run.params.relax_steps]
        u = [ws.analysis.centre_of_mass_velocity(s, run.params)[0] for s in frames]
        assert r["n_frames"] == len(frames) == 17 and r["t_last"] == frames[-1].time
        assert r["u_x"] == pytest.approx(u[-1], rel=1e-12)
        assert r["u_terminal"] == pytest.approx(ws.analysis.terminal_velocity([s.time for s in frames], u).value, rel=1e-12)
        assert math.isfinite(r["theta"]) or "contact angle" in r["note"]  # a block on a slab: a fit, or why not
    assert cli.main(["summarize", str(out), "--csv", str(tmp_path / "s.csv")]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert printed[0].split()[:4] == ["folder", "resolution", "sound_speed", "status"] and len(printed) == 4
    lines = (tmp_path / "s.csv").read_text().splitlines()
    assert lines[0].startswith("folder,resolution,sound_speed,status") and len(lines) == 4
    assert cli.main(["summarize", str(tmp_path / "none")]) == 2 and "does not exist" in capsys.readouterr().err


def test_scene_options_are_checked_before_anything_runs(tmp_path, capsys):
    scene = Path(__file__).resolve().parents[1] / "scenes" / "sessile_droplet.py"
    out = tmp_path / "never"
    for argv, message in [
        (["--set", "volum=3"], "unknown scene option(s) ['volum']"),
        (["--sweep", "volume_ul=1.5,abc"], "scene option volume_ul takes a finite number (default 1.0), not 'abc'"),
        (["--set", "contact_angle=30", "--sweep", "contact_angle=60,90"], "given more than once"),
        (["--sweep", "contact_angle="], "give NAME=V1,V2,..."),
        (["--set", "contact_angle"], "give NAME=VALUE"),
        (["--sweep", "contact_angle=60,90", "--resume", str(tmp_path / "x.h5")], "--resume continues one run"),
    ]:
        assert cli.main(["run", str(scene), "--out", str(out), *argv]) == 2
        assert message in capsys.readouterr().err
    assert not out.exists()
    assert cli.main(["run", str(scene), "--options"]) == 0
    listed = capsys.readouterr().out
    assert "volume_ul = 1.0  # droplet volume [uL]" in listed and "contact_angle = 90.0" in listed
    assert "resolution = 1.0" in listed


@pytest.mark.parametrize("text, value", [("30", 30), ("1e-4", 1e-4), ("true", True), ("False", False), ("none", None),
                                         ("[1, 2.5]", [1, 2.5]), ("water", "water"), (" 0.5 ", 0.5), (".5", 0.5),
                                         ("+5", 5), ("-2.", -2.0), ("1_000", 1000), ("2024", 2024)])
def test_option_values_with_no_default_to_go_by(text, value):
    assert sweep.option_value(text) == value and type(sweep.option_value(text)) is type(value)


@pytest.mark.parametrize("default, text, value", [(1.0, "30", 30.0), (1.0, ".5", 0.5), (50, "20", 20), (50, "2e1", 20),
                                                  (True, "false", False), (True, "1", True), ("x", "2024", "2024"),
                                                  (None, "0.005", 0.005), (None, "[64, 32]", [64, 32])])
def test_option_values_take_their_defaults_kind(default, text, value):
    got = sweep.convert("opt", text, default)
    assert got == value and type(got) is type(value)


@pytest.mark.parametrize("default, text, message", [(50, "2.5", "a whole number"), (1.0, "abc", "a finite number"),
                                                    (1.0, "nan", "a finite number"), (1.0, "1e400", "a finite number"),
                                                    (True, "maybe", "true or false")])
def test_option_values_of_the_wrong_kind_are_named(default, text, message):
    with pytest.raises(ValueError, match=f"scene option opt takes {message}"):
        sweep.convert("opt", text, default)


def test_sweep_plans_every_combination_and_refuses_clashes():
    defaults = {"inclination": 20.0, "grid": None, "label": "a"}
    runs = sweep.plan_runs([("label", "b")], [("inclination", ["20", "35"]), ("grid", ["[64,32]", "[128,64]"])], defaults, 1.0)
    assert runs == [{"resolution": 1.0, "label": "b", "inclination": i, "grid": g}
                    for i in (20.0, 35.0) for g in ([64, 32], [128, 64])]
    assert [sweep.folder_name(r, ["inclination", "grid"]) for r in runs][:2] == [
        "inclination-20.0_grid-_64_32", "inclination-20.0_grid-_128_64"]
    res = sweep.plan_runs([], [("resolution", ["1", "2"])], defaults, 1.0)
    assert [r["resolution"] for r in res] == [1.0, 2.0]
    for sets, sweeps, message in [
        ([], [("inclination", ["6", "6.0"])], "value 6.0 is given twice"),
        ([], [("label", ["a/b", "a_b"])], "would share the output folder"),
        ([("inclination", "3")], [("inclination", ["6"])], "given more than once"),
        ([], [("resolution", ["0"])], "resolution must be a positive number"),
        ([("incline", "3")], [], "unknown scene option"),
    ]:
        with pytest.raises(ValueError, match=message):
            sweep.plan_runs(sets, sweeps, defaults, 1.0)
    assert sweep.split_values("[64,32],[128,64], 3") == ["[64,32]", "[128,64]", "3"]


def test_info_lists_versions_and_devices(capsys):
    assert cli.main(["info"]) == 0
    out = capsys.readouterr().out
    assert f"warpsph   {ws.__version__}" in out
    assert "Warp" in out and "h5py" in out and "devices:" in out


@needs_engine
def test_scene_script_and_console_entry_point_exit_codes(scene_file, tmp_path):
    """`python SCENE.py` and `python -m warpsph.cli run` end to end, as a user runs them."""
    env = env_with_repo()
    out = tmp_path / "out"
    p = subprocess.run(
        [sys.executable, str(scene_file), "--device", DEVICE, "--out", str(out), "--steps", "4", "--frames", "2",
         "--format", "hdf5"],
        env=env, capture_output=True, text=True,
    )
    assert p.returncode == 0, p.stderr
    assert "tiny finished" in p.stdout and "\r" not in p.stderr  # CI: no bar redraws
    assert "100.0%" in p.stderr
    p = subprocess.run(
        [sys.executable, "-m", "warpsph.cli", "run", str(scene_file), "--out", str(out), "--resume",
         str(tmp_path / "nope.h5"), "--format", "hdf5"],
        env=env, capture_output=True, text=True,
    )
    assert p.returncode == 2 and "does not exist" in p.stderr


def test_calibrate_anneal_is_given_in_ms_per_h_over_dx(tmp_path, monkeypatch, capsys):
    """--anneal-ms / --anneal-mach become the same physical anneal at every h/dx (steps = T / dt,
    u0 = mach c), appended to the relaxation; bad values are refused before anything runs."""
    import warpsph.calibration as cal
    from warpsph.scene import water_parameters

    seen = []

    def fake_calibrate(*, h_over_dx, schedule, **kw):
        seen.append((h_over_dx, schedule))
        noise.append({k: v for k, v in kw.items() if k.startswith("laplace_")})
        raise ValueError("stop here")

    noise = []

    monkeypatch.setattr(cal, "calibrate", fake_calibrate)
    for h in (3.0, 5.0):
        assert cli.main(["calibrate", "--quick", "--h-over-dx", f"{h:g}", "--anneal-ms", "2", "--anneal-mach", "0.1",
                         "--quench-steps", "50", "--out", str(tmp_path)]) == 2
    for h, sch in seen:
        p = water_parameters(cal.REFERENCE_DX, h_over_dx=h, gravity=0.0)
        dt = min(p.dt_limit_sound(), p.dt_limit_viscous())
        assert sch.anneal_steps == round(2e-3 / dt)
        assert sch.relax_steps == 300 + sch.anneal_steps + 50  # --quick relaxes 300 steps before it, 50 after
        assert sch.quench_steps == 50
        assert sch.anneal_speed == pytest.approx(0.1 * p.sound_speed)
    assert seen[0][1].anneal_steps != seen[1][1].anneal_steps
    # the Laplace test runs at constant noise by default (u0 = 0.02 c; --quick: a 2000-step window after 500)
    assert noise[0] == {"laplace_noise": 0.02, "laplace_window_steps": 2000, "laplace_equilibrate_steps": 500,
                        "laplace_geometry": "sphere"}
    assert cli.main(["calibrate", "--quick", "--laplace-noise", "0.03", "--laplace-window-steps", "400", "--out", str(tmp_path)]) == 2
    assert noise[-1]["laplace_noise"] == 0.03 and noise[-1]["laplace_window_steps"] == 400
    assert cli.main(["calibrate", "--quick", "--laplace-geometry", "cylinder", "--out", str(tmp_path)]) == 2
    assert noise[-1]["laplace_geometry"] == "cylinder"
    assert cli.main(["calibrate", "--quick", "--laplace-noise", "0", "--out", str(tmp_path)]) == 2
    assert noise[-1]["laplace_noise"] == 0.0
    for bad in (["--anneal-ms", "-1"], ["--anneal-mach", "0"], ["--quench-steps", "10"], ["--anneal-ms", "1", "--quench-steps", "-1"],
                ["--laplace-noise", "-0.01"], ["--laplace-noise", "nan"], ["--laplace-window-steps", "100"],
                ["--laplace-noise", "0", "--laplace-window-steps", "400"]):
        with pytest.raises(SystemExit) as e:
            cli.main(["calibrate", "--quick", "--out", str(tmp_path / "x"), *bad])
        assert e.value.code == 2
        assert bad[-2] in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_calibrate_names_the_ratios_whose_starts_ended_apart(tmp_path, monkeypatch, capsys):
    """After each table, ``warpsph calibrate`` names the ratios without an established angle (starts more than
    START_SPREAD_TOL apart): here the committed GPU table at h/dx 4, whose ratio 0.3 starts ended 11.8 deg apart."""
    from pathlib import Path

    import warpsph.calibration as cal

    table = cal.CalibrationTable.load(Path(__file__).resolve().parents[1] / "validation" / "data"
                                      / "calibration_gpu_hdx4_water_anneal56.json")
    monkeypatch.setattr(cal, "calibrate", lambda **kw: table)
    monkeypatch.setattr(cal, "plot_tables", lambda tables, path: path)
    assert cli.main(["calibrate", "--quick", "--h-over-dx", "4", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "starts more than 5 degrees apart" in out
    assert "s_fs/s_ff 0.3 (11.8 degrees)" in out
    assert "0.5 (" not in out  # 2.9 degrees apart: established
    assert (tmp_path / "calibration_hdx4.json").exists()


def test_a_script_without_build_is_refused_before_it_runs(tmp_path, capsys):
    """The runner reads the script's top level for a build before importing it: a plain script that runs a
    simulation at import would otherwise run in full before the refusal."""
    marker = tmp_path / "ran"
    plain = tmp_path / "plain.py"
    plain.write_text(f"from pathlib import Path\nPath({str(marker)!r}).write_text('ran')\n")
    assert cli.main(["run", str(plain), "--out", str(tmp_path / "out")]) == 2
    assert "defines no build" in capsys.readouterr().err
    assert not marker.exists() and not (tmp_path / "out").exists()
    nested = tmp_path / "nested.py"  # a build bound inside a top-level try is found
    nested.write_text("try:\n    from nowhere import build\nexcept ImportError:\n    def build(resolution=1.0):\n"
                      "        return None\n")
    assert callable(cli.load_scene_build(nested))
    for src, binds in (("match 1:\n    case _:\n        def build(resolution=1.0): pass\n", True),
                       ("for build in [print]:\n    pass\n", True), ("def f():\n    build = 1\n", False),
                       ("class A:\n    def build(self): pass\n", False), ("f = lambda build: build\n", False)):
        nested.write_text(src)
        assert cli._defines_build(nested) is binds, src


@needs_engine
def test_refused_runs_leave_no_output_folder_and_resume_keeps_the_frame_spacing(build, tmp_path, scene_file, capsys):
    """A run refused before it starts (bad checkpoint or frames) leaves no empty folder it created, and keeps one
    that was there; a resumed run keeps the checkpoint's frame spacing (the frames written before it keep their
    times)."""
    fresh = tmp_path / "fresh" / "deeper"
    with pytest.raises(ValueError, match="does not exist"):
        runner.run_scene(build(), device=DEVICE, out=fresh, resume=tmp_path / "nope.h5", formats=("hdf5",), progress=False)
    with pytest.raises(ValueError, match="frames = -2"):
        runner.run_scene(build(), device=DEVICE, out=fresh, frames=-2, formats=("hdf5",), progress=False)
    assert not (tmp_path / "fresh").exists()
    there = tmp_path / "there"
    there.mkdir()
    with pytest.raises(ValueError, match="frames = -2"):
        runner.run_scene(build(), device=DEVICE, out=there, frames=-2, formats=("hdf5",), progress=False)
    assert there.is_dir()
    out = tmp_path / "out"
    runner.run_scene(build(), device=DEVICE, out=out, steps=4, frames=2, formats=("hdf5",), progress=False)
    ckpt = out / "tiny.checkpoint.h5"
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    with pytest.raises(ValueError, match=r"frames = 5 on a resumed run .* leave --frames out \(it then writes 3 frames"):
        runner.run_scene(build(), device=DEVICE, out=out, steps=6, frames=5, resume=ckpt, formats=("hdf5",), progress=False)
    with pytest.raises(ValueError, match=r"steps = 7 steps ends the resumed run 3.5 frame intervals .* give steps = 6 or 8"):
        runner.run_scene(build(), device=DEVICE, out=out, steps=7, resume=ckpt, formats=("hdf5",), progress=False)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before  # nothing lost
    res = runner.run_scene(build(), device=DEVICE, out=out, steps=6, frames=3, resume=ckpt, formats=("hdf5",), progress=False)
    assert res.frames_written == 1
    with h5py.File(out / "tiny.vtkhdf", "r") as f:
        assert [int(s) for s in f["warpsph/Step"][:]] == [0, 2, 4, 6]  # the spacing of 2 steps kept
    assert read_checkpoint(ckpt)[1].step == 6


def test_a_device_that_is_not_there_is_a_clear_error(build, tmp_path, capsys):
    import warp as wp

    if wp.is_cuda_available():
        pytest.skip("this machine has CUDA")
    with pytest.raises(ValueError, match="device 'cuda' is not available here"):
        ws.Simulation(build().params, build().particles, device="cuda")
    fresh = tmp_path / "fresh"
    with pytest.raises(ValueError, match="device 'cuda' is not available here"):
        runner.run_scene(build(), device="cuda", out=fresh, formats=("hdf5",), progress=False)
    assert not fresh.exists()
    assert cli.main(["calibrate", "--quick", "--device", "cuda", "--out", str(fresh)]) == 2
    assert "device 'cuda' is not available here" in capsys.readouterr().err and not fresh.exists()


@needs_engine
def test_a_sweep_finds_its_unbuildable_runs_before_the_first_run(scene_file, tmp_path, monkeypatch, capsys):
    out = tmp_path / "study"
    seen = []
    real = runner.run_scene

    def spy(scene, **kw):  # what sweep.json says when each run starts
        seen.append([r["outcome"] for r in json.loads((out / "sweep.json").read_text())["runs"]])
        return real(scene, **kw)

    monkeypatch.setattr(runner, "run_scene", spy)
    code = cli.main(["run", str(scene_file), "--device", DEVICE, "--out", str(out), "--steps", "2", "--frames", "1",
                     "--format", "hdf5", "--no-progress", "--sweep", "sound_speed=6,-1"])
    assert code == 2
    assert len(seen) == 1 and seen[0][1].startswith("not built:") and "sound_speed" in seen[0][1]
    assert "sweep run 2 of 2 (sound_speed--1) cannot be built" in capsys.readouterr().err


def test_calibrate_refuses_a_bad_ratio_or_h_over_dx_before_anything_runs(tmp_path, capsys):
    for bad, match in ((["--ratios", "-0.5"], "ratio = -0.5"), (["--h-over-dx", "3,0"], "h_over_dx"),
                       (["--radii", "0"], "radius = 0.0 h")):
        out = tmp_path / "cal"
        assert cli.main(["calibrate", "--quick", *bad, "--out", str(out)]) == 2
        assert match in capsys.readouterr().err and not out.exists()
