"""The command line's error boundary: one line on stderr, exit status by kind, no traceback unless --debug.

Status 2: an error the user caused (bad parameter, unknown name, missing file); 3: the run failed on
valid input (diverged), with ``--out`` keeping the rows computed before the failure; 1: a defect.
"""

import pandas as pd
import pytest

from workbench.cli import main
from workbench.solve.run import DivergenceError


def _call(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_unknown_vehicle_template_is_a_user_error(capsys):
    status, _, err = _call(capsys, "run", "vehicle_curve", "--param", "vehicle=no_such_car",
                           "--param", "duration_s=0.01")
    assert status == 2
    assert "no_such_car" in err and "Traceback" not in err
    assert err.startswith("workbench run: ") and len(err.strip().splitlines()) == 1


def test_unknown_scenario_names_the_known_ones(capsys):
    status, _, err = _call(capsys, "run", "no_such_study")
    assert status == 2 and "vehicle_curve" in err and "Traceback" not in err


def test_out_of_range_parameter_names_parameter_and_range(capsys):
    status, _, err = _call(capsys, "run", "vehicle_curve", "--param", "friction=1.5")
    assert status == 2 and "friction" in err and "1.5" in err and "Traceback" not in err


def test_diverging_run_exits_3_and_keeps_the_rows_computed(capsys, helper, tmp_path):
    out = tmp_path / "channels.parquet"
    status, _, err = _call(capsys, "run", "_scenarios_for_tests:DIVERGING", "--out", str(out))
    assert status == 3
    assert "the run failed" in err and "runaway energy" in err and "4e-03" not in err
    assert "wrote the 5 rows computed before the failure" in err and "Traceback" not in err
    kept = pd.read_parquet(out)
    assert list(kept["x_m"]) == pytest.approx([0.0, 2e-3, 4e-3, 6e-3, 8e-3])


def test_diverging_run_without_out_still_exits_3(capsys, helper):
    status, _, err = _call(capsys, "run", "_scenarios_for_tests:DIVERGING")
    assert status == 3 and "wrote" not in err


def test_a_defect_is_one_line_pointing_at_debug(capsys, helper):
    status, _, err = _call(capsys, "run", "_scenarios_for_tests:BUGGY")
    assert status == 1
    assert "internal error (IndexError" in err and "--debug" in err and "Traceback" not in err


@pytest.mark.parametrize("where", ["front", "back"])
def test_debug_reraises_with_the_traceback(helper, where):
    argv = ["run", "_scenarios_for_tests:DIVERGING"]
    argv = ["--debug", *argv] if where == "front" else [*argv, "--debug"]
    with pytest.raises(DivergenceError):
        main(argv)


def test_unwritable_out_is_a_user_error(capsys, tmp_path):
    target = tmp_path / "missing_folder" / "c.parquet"
    status, _, err = _call(capsys, "run", "vehicle_curve", "--param", "duration_s=0.01", "--out", str(target))
    assert status == 2 and "missing_folder" in err and "Traceback" not in err


def test_out_with_an_unknown_suffix_is_refused_before_the_run(capsys):
    status, _, err = _call(capsys, "run", "vehicle_curve", "--out", "channels.xlsx")
    assert status == 2 and "--out" in err and ".parquet or .csv" in err
