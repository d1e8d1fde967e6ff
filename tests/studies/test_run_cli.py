"""`workbench run <scenario>`: JSON summary, channels file, clear error on a bad parameter."""

import json
import subprocess
import sys

import pandas as pd


def _run(*args):
    return subprocess.run([sys.executable, "-m", "workbench", "run", *args], capture_output=True, text=True,
                          timeout=600)


def test_run_prints_a_json_summary_and_writes_channels(tmp_path):
    out = tmp_path / "channels.parquet"
    res = _run("vehicle_curve", "--param", "duration_s=0.3", "--json", "--out", str(out))
    assert res.returncode == 0, res.stderr
    summary = json.loads(res.stdout.strip().splitlines()[-1])
    # tangent track at rest on its static position: no derailment, wheel loads at the static value
    assert summary["derailed"] is False and summary["derailed_time_s"] is None
    assert 7.0e4 < summary["min_Q_N"] <= summary["max_Q_N"] < 8.0e4  # Q0 = 75.6 kN for this template
    channels = pd.read_parquet(out)
    assert "time_s" in channels and "wheel_11_Q_N" in channels and len(channels) > 10


def test_run_rejects_an_unknown_parameter_by_name():
    res = _run("vehicle_curve", "--param", "nope=1")
    assert res.returncode == 2 and "unknown parameter 'nope'" in res.stderr and "Traceback" not in res.stderr
