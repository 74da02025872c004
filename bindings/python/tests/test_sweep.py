"""coop.sweep(): the table equals the CLI's sweep.csv; errors; the DataFrame."""

import csv
import math

import numpy as np
import pytest

import coop
from support import PAPER, coop_cli

SWEEP = {
    "scenario": PAPER,
    "runs": ["joint_space", "object_space"],
    "set": ["simulation.duration=0.5"],
    "grid": {"object.length": {"from": 0.199, "to": 0.201, "num": 3},
             "simulation.integrator": ["radau", "dopri5"]},
}


def _write_sweep(tmp_path):
    path = tmp_path / "s.yaml"
    lines = [f"scenario: {PAPER}", "runs: [joint_space, object_space]",
             "set: [simulation.duration=0.5]", "grid:",
             "  object.length: {from: 0.199, to: 0.201, num: 3}",
             "  simulation.integrator: [radau, dopri5]"]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_table_equals_the_cli_csv(tmp_path):
    path = _write_sweep(tmp_path)
    coop_cli("sweep", path, "--out", tmp_path / "cli", "--jobs", "2")
    with open(tmp_path / "cli" / "sweep.csv", newline="") as f:
        rows = list(csv.reader(f))
    for source in (path, SWEEP):
        table = coop.sweep(source, jobs=2, as_frame=False)
        assert table.dtype.names == tuple(rows[0])
        assert len(table) == len(rows) - 1 == 12
        for i, row in enumerate(rows[1:]):
            for name, text in zip(rows[0], row):
                value = table[name][i]
                if isinstance(value, str):
                    assert value == text
                elif math.isnan(float(text)):
                    assert math.isnan(value)
                else:
                    assert value == float(text), (name, i)
    assert list(table["simulation.integrator"][:4]) == ["radau", "radau", "dopri5", "dopri5"]
    assert table["index"].dtype == np.int64
    assert set(table["status"]) == {"ok"}


def test_dataframe_when_pandas_is_installed(tmp_path):
    pandas = pytest.importorskip("pandas")
    frame = coop.sweep(SWEEP, jobs=1, out=tmp_path / "out")
    assert isinstance(frame, pandas.DataFrame)
    assert len(frame) == 12
    js = frame[frame["run"] == "joint_space"].groupby("object.length")["h_r_fx_T"].mean()
    # The joint-space bias changes sign with the object error (docs/reproduction.md).
    assert js[0.199] > 0 > js[0.201]
    assert (tmp_path / "out" / "sweep.json").is_file()


def test_bad_sweep_raises_scenario_error_with_location():
    with pytest.raises(coop.ScenarioError) as e:
        coop.sweep({"scenario": PAPER, "grid": {"object.length": []}})
    assert "empty grid" in str(e.value)
    assert e.value.line > 0


def test_existing_records_need_resume(tmp_path):
    coop.sweep(SWEEP, out=tmp_path / "o", as_frame=False)
    with pytest.raises(coop.SweepFolderError):
        coop.sweep(SWEEP, out=tmp_path / "o")
    again = coop.sweep(SWEEP, out=tmp_path / "o", resume=True, as_frame=False)
    assert len(again) == 12
