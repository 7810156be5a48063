"""The GPU batch driver (validation/gpu_batch.py): runs start while their minimum time is left,
a run still going at the end of the budget is stopped and keeps what it wrote, and fetch brings
data and logs back without overwriting a measured file."""

from __future__ import annotations

import importlib.util
import json
import os
import signal
import subprocess
import sys
import tarfile
import time
from pathlib import Path

import pytest


@pytest.fixture(scope="module")
def gb():
    path = Path(__file__).resolve().parents[1] / "validation" / "gpu_batch.py"
    spec = importlib.util.spec_from_file_location("gpu_batch", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["gpu_batch"] = mod  # dataclasses look the module up by name
    spec.loader.exec_module(mod)
    return mod


def write_batch(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "batch.txt"
    path.write_text(text)
    return path


def test_batch_runs_stops_and_fetches(gb, tmp_path):
    writer = ("{python} -c \"import json, sys, time; "
              "[(open(sys.argv[1], 'w').write(json.dumps({'samples': k})), print('sample', k, flush=True), "
              "time.sleep(0.2)) for k in range(COUNT)]\" {data}/STEM.json")
    batch = write_batch(tmp_path, "\n".join([
        "# name min_s command",
        "quick  0   " + writer.replace("COUNT", "3").replace("STEM", "quick"),
        "slow   0   " + writer.replace("COUNT", "1000").replace("STEM", "slow"),  # stopped by the budget
        "late   60  " + writer.replace("COUNT", "1").replace("STEM", "late"),
        "fails  0   {python} -c 'raise SystemExit(3)'",
    ]))
    out, work = tmp_path / "out", tmp_path / "work"
    jobs = {j.name: j for j in gb.run_batch(gb.read_batch(batch), out, budget_s=3.0, parallel=2,
                                             ckpt=tmp_path / "ckpt", work=work, poll_s=0.05)}
    assert jobs["quick"].status == "finished" and jobs["quick"].rc == 0
    assert jobs["slow"].status == "stopped by the budget"
    assert jobs["late"].status.startswith("not started")
    assert jobs["fails"].status == "finished" and jobs["fails"].rc == 3
    assert 2.5 < jobs["slow"].start_s + jobs["slow"].wall_s < 9.0
    assert sorted(p.name for p in out.iterdir()) == ["out.tgz", "summary.txt"]

    with tarfile.open(out / "out.tgz") as tar:
        names = set(tar.getnames())
    assert {"data/quick.json", "data/slow.json", "logs/quick.log", "logs/slow.log", "summary.txt"} <= names
    assert "data/late.json" not in names

    data = tmp_path / "validation_data"
    data.mkdir()
    (data / "slow.json").write_text('{"measured": "earlier"}')
    written = gb.fetch(out / "out.tgz", "session0_call1", data)
    assert json.loads((data / "quick.json").read_text()) == {"samples": 2}
    assert json.loads((data / "slow.json").read_text()) == {"measured": "earlier"}  # kept
    stopped = json.loads((data / "slow.json.session0_call1").read_text())["samples"]
    assert 3 <= stopped < 1000  # what the stopped run had written
    assert (data / "gpu_logs" / "session0_call1_quick.log").read_text().splitlines() == [f"sample {k}" for k in range(3)]
    summary = (data / "gpu_logs" / "session0_call1_gpu.txt").read_text()
    assert "late\tnot started" in summary and "fails\tfinished\t3" in summary
    assert len(written) == 6  # 2 data files, 3 logs (late has none), the summary
    gb.fetch(out / "out.tgz", "session0_call1", data, overwrite=["slow.json"])
    assert json.loads((data / "slow.json").read_text())["samples"] == stopped
    tails = gb.log_tails(list(jobs.values()), work)
    assert "--- quick (finished, rc 0)\nsample 0\nsample 1\nsample 2" in tails


@pytest.mark.parametrize("text, message", [
    ("a 10\n", "expected 'name min_s command'"),
    ("a ten echo\n", "min_s must be a number"),
    ("a 1 echo\na 2 echo\n", "used twice"),
    ("a/b 1 echo\n", "may hold only"),
    ("# nothing\n", "no runs"),
])
def test_bad_batch_lines_are_named(gb, tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        gb.read_batch(write_batch(tmp_path, text))


def test_only_selects_runs_in_batch_order(gb, tmp_path):
    jobs = gb.read_batch(write_batch(tmp_path, "a 1 echo a\nb 1 echo b\nc 1 echo c\n"))
    assert [j.name for j in gb.select(jobs, ["c", "a"])] == ["a", "c"]
    assert gb.select(jobs, None) == jobs
    with pytest.raises(ValueError, match="no run named d in the batch"):
        gb.select(jobs, ["d", "a"])


def test_runs_that_ignore_sigterm_are_killed_together(gb, tmp_path):
    stubborn = ("{python} -c 'import os, signal, sys, time; signal.signal(signal.SIGTERM, signal.SIG_IGN); "
                "open(sys.argv[1], \"w\").write(str(os.getpid())); time.sleep(60)' {data}/NAME.pid; echo after")
    batch = write_batch(tmp_path, "".join(f"s{k} 0 {stubborn.replace('NAME', f's{k}')}\n" for k in range(3)))
    t0 = time.monotonic()
    # 4 s of budget: time for three Pythons to start and write their pid files on a loaded 2-core CI machine
    jobs = gb.run_batch(gb.read_batch(batch), tmp_path / "out", budget_s=4.0, parallel=3, ckpt=tmp_path / "ckpt",
                        work=tmp_path / "work", poll_s=0.05)
    assert time.monotonic() - t0 < 15.0  # one shared 5 s grace after the 4 s budget, not one per run (19 s)
    assert all(j.status == "stopped by the budget" and j.rc != 0 for j in jobs)
    pids = [int((tmp_path / "work" / "data" / f"s{k}.pid").read_text()) for k in range(3)]
    # the shell's child that ignored SIGTERM is gone too (SIGKILL is delivered asynchronously: allow it 2 s to exit)
    deadline = time.monotonic() + 2.0
    while any(running(pid) for pid in pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(running(pid) for pid in pids)


def test_budget_counts_from_started_at(gb, tmp_path):
    batch = write_batch(tmp_path, "a 30 {python} -c pass\n")
    jobs = gb.run_batch(gb.read_batch(batch), tmp_path / "out", budget_s=40.0, ckpt=tmp_path / "ckpt",
                        work=tmp_path / "work", poll_s=0.05, started_at=time.time() - 20.0)
    assert jobs[0].status.startswith("not started (20 s left, needs 30 s)")


def test_driver_stopped_by_sigterm_packs_and_stops_its_runs(tmp_path):
    script = Path(__file__).resolve().parents[1] / "validation" / "gpu_batch.py"
    pid_file = tmp_path / "child.pid"
    batch = write_batch(tmp_path, f"long 0 {{python}} -c 'import os, time; open(\"{pid_file}\", \"w\").write(str(os.getpid())); "
                                  f"print(\"started\", flush=True); time.sleep(60)'\n")
    driver = subprocess.Popen([sys.executable, str(script), "run", str(batch), "--out", str(tmp_path / "out"),
                               "--work", str(tmp_path / "work"), "--checkpoint-dir", str(tmp_path / "ckpt"),
                               "--budget", "60"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.monotonic() + 30.0
    while not pid_file.exists() or not pid_file.read_text():
        assert time.monotonic() < deadline and driver.poll() is None
        time.sleep(0.05)
    driver.send_signal(signal.SIGTERM)
    out, _ = driver.communicate(timeout=30)
    assert driver.returncode == 1
    assert "long\tstopped: the driver got SIGTERM" in (tmp_path / "out" / "summary.txt").read_text()
    assert "--- long (stopped: the driver got SIGTERM" in out and "started" in out
    with tarfile.open(tmp_path / "out" / "out.tgz") as tar:
        assert "logs/long.log" in tar.getnames()
    assert not running(int(pid_file.read_text()))


def running(pid: int) -> bool:
    """Whether a process is alive (a zombie waiting for a parent that is gone counts as ended)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = Path(f"/proc/{pid}/stat")
    return not (stat.exists() and stat.read_text().rsplit(")", 1)[1].split()[0] == "Z")


def test_fetch_keeps_a_cut_json_beside(gb, tmp_path):
    work = tmp_path / "work"
    (work / "data").mkdir(parents=True)
    (work / "data" / "cut.json").write_text('{"samples": [1, 2')
    gb.pack(work, tmp_path / "out.tgz")
    data = tmp_path / "data"
    data.mkdir()
    assert gb.fetch(tmp_path / "out.tgz", "s1", data) == [data / "cut.json.s1"]
    assert not (data / "cut.json").exists()
    with pytest.raises(ValueError, match="--overwrite names other.json"):
        gb.fetch(tmp_path / "out.tgz", "s1", data, overwrite=["other.json"])


def test_sigterm_while_a_run_starts_waits_until_it_can_be_stopped(gb):
    handler = gb._Sigterm()
    handler.starts()
    handler(signal.SIGTERM, None)  # between the fork and the list of runs: noted, not raised
    with pytest.raises(gb._Terminated):
        handler.started()
    with pytest.raises(gb._Terminated):
        gb._Sigterm()(signal.SIGTERM, None)  # at any other time it raises at once


def test_fetched_logs_carry_no_machine_paths(gb, tmp_path):
    """The device machine's absolute paths in a log become names: the data folder, checkpoints, Warp's cache, others."""
    work = tmp_path / "work"
    (work / "logs").mkdir(parents=True)
    (work / "logs" / "run.log").write_text(
        "   Kernel cache:\n     /srv/u/.cache/warp/1.20.1\n"
        "found /scratch/warpsph-checkpoints/a.h5: 7 window samples\n"
        "wrote /scratch/warpsph-batch/data/sliding_gpu_x.json (302 s)\n"
        "see /opt/someone/file.txt; ratio 1/2 and <out>/b.json stay\n")
    (work / "summary.txt").write_text("name\tstatus\nx\tfinished\t/opt/elsewhere\n")
    gb.pack(work, tmp_path / "out.tgz")
    data = tmp_path / "data"
    data.mkdir()
    gb.fetch(tmp_path / "out.tgz", "s1", data)
    assert (data / "gpu_logs" / "s1_run.log").read_text() == (
        "   Kernel cache:\n     <warp cache>/1.20.1\n"
        "found <ckpt>/a.h5: 7 window samples\n"
        "wrote <out>/sliding_gpu_x.json (302 s)\n"
        "see <path> ratio 1/2 and <out>/b.json stay\n")
    assert (data / "gpu_logs" / "s1_gpu.txt").read_text() == "name\tstatus\nx\tfinished\t<path>\n"
