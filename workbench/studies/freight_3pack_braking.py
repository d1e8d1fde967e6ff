"""Study ``freight_3pack_braking``, part 1: dynamic braking of 2 x SS4 + 105 empty C80 (freight paper sec. 4.1,
Fig. 12), on the longitudinal train dynamics of :mod:`workbench.ltd`.

``run()`` simulates the scenario in ``data/freight_3pack_braking/`` and
returns speed and every coupling force in time; ``compare_with_paper(result)``
sets the workbench's numbers beside the paper's (read from
``data/freight_3pack_braking/paper_targets.toml``, never used by the model).
"""

from __future__ import annotations

import dataclasses
import tomllib

import numpy as np
import pandas as pd

from ..ltd.data import BrakingCase, load_scenario
from ..ltd.integrate import LtdResult, simulate
from ..ltd.model import pack_couplings
from ..params import ParameterError, data_path

STUDY = "freight_3pack_braking"
SMOOTHING_S = 0.5  # moving-average window for the fluctuation measure (removes the step-scale ripple)


def run(scenario: BrakingCase | None = None, **overrides) -> LtdResult:
    """Simulate the dynamic-braking scenario.

    Parameters
    ----------
    scenario : BrakingCase, optional
        Default: ``load_scenario("freight_3pack_braking")``.
    **overrides
        Fields of :class:`~workbench.ltd.data.BrakingCase` to replace (e.g.
        ``duration=20.0``), or ``dt`` / ``record_vehicles`` / ``method`` for the integrator.

    Returns
    -------
    LtdResult
        ``result.frame``: ``time_s``, ``speed_m_s`` (lead locomotive), ``position_m``,
        ``coupler_<i>_force_N`` (> 0 tension) for every coupling i = 1..106.

    References
    ----------
    Freight paper sec. 2.1 and 4.1 (scenario), eqs. (2)-(5) (model).
    """
    sc = scenario or load_scenario(STUDY)
    sim_keys = {"dt", "record_vehicles", "method"}
    sim = {k: overrides.pop(k) for k in list(overrides) if k in sim_keys}
    if overrides:
        sc = dataclasses.replace(sc, **overrides)
    return simulate(sc.train, sc.route, sc.controls, initial_speed=sc.initial_speed, duration=sc.duration,
                    output_interval=sc.output_interval, force_bound=sc.force_bound,
                    head_position=sc.head_position, **sim)


def fluctuation_end(time, compression, window=SMOOTHING_S) -> float:
    """Time [s] of the deepest trough of a compression force between its first peak and the end of the record.

    The measure of the paper's "the coupler forces fluctuate a lot at the initial 13 seconds.
    Then ... increase rapidly" (sec. 4.1): the compression is smoothed by a moving average over
    ``window`` [s]; the first peak is the first local maximum above 10 % of the final value; the
    fluctuation ends at the lowest smoothed value after it, where the growth starts. A record
    with no such peak returns its first time.
    """
    time = np.asarray(time, float)
    c = np.asarray(compression, float)
    dt = float(np.median(np.diff(time)))
    w = max(1, int(round(window / dt)))
    smooth = np.convolve(c, np.ones(w) / w, mode="same")
    # the edges of a 'same' convolution average in zeros: keep the raw values there
    half = w // 2
    smooth[:half], smooth[len(c) - half:] = c[:half], c[len(c) - half:]
    mid = smooth[1:-1]
    peaks = np.flatnonzero((mid >= smooth[:-2]) & (mid > smooth[2:]) & (mid > 0.1 * smooth[-1]))
    if not peaks.size:
        return float(time[0])
    kp = int(peaks[0]) + 1
    return float(time[kp + int(np.argmin(smooth[kp:]))])


def _targets() -> dict:
    with open(data_path(STUDY, "paper_targets"), "rb") as fh:
        return tomllib.load(fh)


def compare_with_paper(result: LtdResult) -> pd.DataFrame:
    """Paper vs workbench for Fig. 12 / sec. 4.1, one row per quantity, with the reason for a difference.

    The paper's numbers are read from ``data/freight_3pack_braking/paper_targets.toml``
    (paper sec. 4.1, Fig. 12). Coupler forces are compared as compression magnitudes
    (see the ``interpretation`` entries there).

    Returns
    -------
    pandas.DataFrame
        Columns ``quantity``, ``unit``, ``paper``, ``workbench``, ``difference``
        (workbench - paper), ``relative`` ((workbench - paper) / |paper|), ``why``.
    """
    tg = _targets()
    fr = result.frame
    t = fr["time_s"].to_numpy()
    v_kmh = fr["speed_m_s"].to_numpy() * 3.6
    front, rear = pack_couplings(result.train, 2)
    f_front = fr[f"coupler_{front}_force_N"].to_numpy()
    f_rear = fr[f"coupler_{rear}_force_N"].to_numpy()
    v_target = tg["speed_target"]["value"]
    below = np.flatnonzero(v_kmh <= v_target)
    if below.size:
        k = int(below[0])
        if k > 0:  # interpolate the crossing between output rows
            w = (v_kmh[k - 1] - v_target) / (v_kmh[k - 1] - v_kmh[k])
            t36 = t[k - 1] + w * (t[k] - t[k - 1])
            ff = f_front[k - 1] + w * (f_front[k] - f_front[k - 1])
            fb = f_rear[k - 1] + w * (f_rear[k] - f_rear[k - 1])
        else:
            t36, ff, fb = t[0], f_front[0], f_rear[0]
        horizon = t <= t36
    else:
        t36, ff, fb = np.nan, np.nan, np.nan
        horizon = np.ones_like(t, bool)
    t_fl = fluctuation_end(t[horizon], -f_front[horizon])
    common = ("our SS4 dynamic-brake curve (recalled, unconfirmed), 20 t wagons, TB/T 1407 resistance (recalled) and "
              "the grade profile (assumed within the paper's range) are not the paper's, which it does not give")
    rows = [
        ("time at which the lead speed reaches 36 km/h", "s", tg["time_at_speed_target"]["value"], t36,
         "deceleration = (dynamic brake + resistance - grade force) / train mass: " + common + "; our brake "
         "curve is flat below 50 km/h, so our deceleration and coupler forces stop growing near 40 s, while the "
         "paper's keep growing to 68 s (its brake force still rises as the speed falls)"),
        (f"front coupler (no. {front}) of the 2nd 3-pack at 36 km/h, compression", "kN",
         abs(tg["front_coupler_force"]["value"]), -ff / 1e3,
         "quasi-static: (mass behind) x deceleration + its grade force - its resistance; same inputs as above "
         "(our deceleration is higher: we reach 36 km/h ~11 s earlier), and our 60 % is of the full-notch "
         "curve at the current speed"),
        (f"rear coupler (no. {rear}) of the 2nd 3-pack at 36 km/h, compression", "kN",
         abs(tg["rear_coupler_force"]["value"]), -fb / 1e3,
         "as the front coupler, for 3 wagons fewer behind; the paper's front-rear difference (4 kN) also "
         "depends on the pack's own inertia and resistance"),
        ("duration of the initial fluctuation of the front coupler force", "s",
         tg["fluctuation_duration"]["value"], t_fl,
         "measured here as the deepest trough of the 0.5 s-smoothed compression after its first peak, before "
         "36 km/h (the paper reads it off Fig. 12); set by the assumed brake ramp (10 s), the entry into the "
         "assumed 400 m curve, the slack and the assumed gear curves and ev"),
    ]
    out = pd.DataFrame(rows, columns=["quantity", "unit", "paper", "workbench", "why"])
    out["difference"] = out["workbench"] - out["paper"]
    out["relative"] = out["difference"] / out["paper"].abs()
    return out[["quantity", "unit", "paper", "workbench", "difference", "relative", "why"]]
