"""The GPU batch driver (validation/gpu_batch.py): runs start while their minimum time is left,
a run still going at the end of the budget is stopped and keeps what it wrote, and fetch brings
data and logs back without overwriting a measured file."""

from __future__ import annotations

import importlib.util
import json
import sys
import tarfile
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
        "slow   0   " + writer.replace("COUNT", "1000").replace("STEM", "slow") + "  # stopped by the budget",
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
    gb.fetch(out / "out.tgz", "session0_call1", data, overwrite=True)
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
