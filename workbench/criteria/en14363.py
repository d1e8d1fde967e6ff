r"""EN 14363 / UIC 518 running-safety assessment on simulated channels.

Processing of the normal measuring method, as far as the reference sheet and
the KTH paper give it (``(Y/Q)_{20 Hz, 2 m, mean, 99.85 %}``)::

    channel(t) --20 Hz low-pass--> sliding mean over 2 m of track (0.5 m step)
               --> 0.15 % and 99.85 % values --> compared with the limit

============================  =====================================================  ==========================
item                          here                                                   status
============================  =====================================================  ==========================
cut-off 20 Hz (">= 20 Hz")    ``cutoff_hz=20.0``                                     confirmed (gensys.se
                                                                                     UIC518_tests; KTH eq. 1-2)
filter type                   Butterworth order 4, run forward and backward          assumed: the sources give
                              (zero phase, net gain 1/(1 + (f/fc)^8), -6 dB at fc)   the cut-off only
sliding mean 2 m, step 0.5 m  mean of the piecewise-linear signal over each window   confirmed (same sources)
percentiles 0.15 / 99.85 %    ``numpy.percentile``, linear interpolation             values confirmed;
                                                                                     interpolation rule assumed
two-sided assessed value      max(|P0.15|, |P99.85|)                                 assumed (sign conventions
                                                                                     differ by side)
Y/Q formed before filtering   ratio of the raw forces, then the processing           assumed (KTH subscript
                                                                                     order)
============================  =====================================================  ==========================

The sliding mean is over position, not time: a simulated vehicle's channels
are sampled in time, so each sample also needs the track position of the
wheelset (``position_m``), strictly increasing; the spacing need not be
uniform.

Limits (values, sources and status in :mod:`.limits`): (Y/Q)_2m <= 0.8
(confirmed), track-shift force (Sum Y)_2m <= alpha (10 kN + 2 Q0/3) (Prud'homme;
formula confirmed by the KTH paper eq. 1 with alpha = 1; alpha values
unconfirmed), wheel unloading dQ/Q0 <= 0.6 (twist test; recalled), UIC 518 Q,
Yqst, Qqst (recalled).

References
----------
EN 14363:2005/2016, Railway applications - Testing for the acceptance of running
characteristics of railway vehicles (not read; through the sources below).
UIC 518, Testing and approval of railway vehicles from the point of view of their
dynamic behaviour (4th ed. 2009; summaries only).
gensys.se/course/UIC518_tests.html (assessment quantities, filters, windows, percentiles).
Brabie, D., Andersson, E. (2009). On minimizing derailment risks and consequences for
passenger trains at higher speeds. Proc. IMechE Part F 223, 543, eqs (1)-(2).
``../shared/reference/derailment_criteria.md`` and ``derailment_criteria_limits.csv``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from workbench.params import ParameterError, finite, in_range, positive

from ._common import increasing, optional_abscissa, ratio, result, same_length
from ._common import signal as _channel
from .limits import LIMITS, Limit

__all__ = ["SlidingMean", "en14363_lowpass", "en14363_sliding_mean", "en14363_percentile", "en14363_process",
           "en14363_assessed_value", "en14363_yq_check", "track_shift_force_limit", "en14363_track_shift_force_check",
           "wheel_unloading", "en14363_wheel_unloading_check", "uic518_vertical_force_check",
           "uic518_quasi_static_check"]

_SOURCE = "EN 14363 / UIC 518 (gensys.se UIC518_tests; KTH paper eqs 1-2); reference sheet"
_FILTER_ORDER = 4  # assumed: the sources give the cut-off only


class SlidingMean(NamedTuple):
    """Sliding means over track position.

    Attributes
    ----------
    position_m : numpy.ndarray
        Window centres [m].
    mean : numpy.ndarray
        Mean of the signal over each window (signal's unit).
    """

    position_m: np.ndarray
    mean: np.ndarray


def en14363_lowpass(signal, time_s, cutoff_hz: float = 20.0):
    """Zero-phase low-pass filter of a uniformly sampled channel (EN 14363 20 Hz filter).

    Parameters
    ----------
    signal : array_like
        The channel (any unit).
    time_s : array_like
        Sample times [s], strictly increasing and uniform (relative spread of
        the steps below 1e-6).
    cutoff_hz : float
        Cut-off frequency fc [Hz], > 0 and below half the sampling rate
        (EN 14363 / UIC 518: 20 Hz, "at least 20 Hz").

    Returns
    -------
    numpy.ndarray
        Filtered channel, same length.

    Notes
    -----
    A 4th-order Butterworth low-pass (second-order sections) run forward and
    backward (``scipy.signal.sosfiltfilt``): no phase shift, so a peak stays
    where it is along the track, and a net gain 1/(1 + (f/fc)^8) (digital
    design, bilinear with pre-warping): 0.99998 at 5 Hz, 0.5 at 20 Hz,
    1.4e-4 at 60 Hz for 1 kHz sampling. The filter type and order are
    assumed (the sources state the cut-off only). The ends are padded by odd
    reflection (scipy's default), so the first and last few filter time
    constants carry an edge transient.

    References
    ----------
    gensys.se/course/UIC518_tests.html (cut-off >= 20 Hz); KTH paper eqs (1)-(2)
    (subscript "20 Hz"); ``../shared/reference/derailment_criteria.md``.
    """
    x = _channel("signal", signal)
    t = increasing("time_s", time_s, "s")
    same_length(signal=x, time_s=t)
    fs = _uniform_rate(t)
    fc = positive("cutoff_hz", cutoff_hz, "Hz")
    if not fc < 0.5 * fs:
        raise ParameterError("cutoff_hz", fc, f"below half the sampling rate ({0.5 * fs:g} Hz)", "Hz")
    from scipy import signal as _sig  # here, not at import: scipy.signal takes ~1 s to import

    sos = _sig.butter(_FILTER_ORDER, fc, btype="low", fs=fs, output="sos")
    pad = 3 * (2 * len(sos) + 1)
    if x.size <= pad:
        raise ParameterError("signal", f"{x.size} samples", f"more than {pad} samples for the zero-phase filter")
    return _sig.sosfiltfilt(sos, x, padlen=pad)


def en14363_sliding_mean(signal, positions_m, window_m: float = 2.0, step_m: float | None = 0.5) -> SlidingMean:
    """Sliding mean of a channel over track position (EN 14363 / UIC 518 2 m mean).

    Parameters
    ----------
    signal : array_like
        The channel (any unit).
    positions_m : array_like
        Track position of each sample [m], strictly increasing; spacing may
        be non-uniform.
    window_m : float
        Window length w [m], > 0 and not longer than the record (2 m in EN 14363).
    step_m : float or None
        Distance between window centres [m] (0.5 m in EN 14363 / UIC 518),
        the first centre at positions_m[0] + w/2; None puts a centre at every
        sample whose window lies inside the record.

    Returns
    -------
    SlidingMean
        Window centres [m] and means.

    Notes
    -----
    Each mean is the exact integral of the piecewise-linear interpolant of the
    samples over [c - w/2, c + w/2], divided by w: a ramp gives its value at
    the centre exactly, with any spacing, and a sine of wavelength L
    gives its centre value times sin(pi w/L)/(pi w/L) (zero when w = L).
    Windows never extend past the record (no padding).

    References
    ----------
    gensys.se/course/UIC518_tests.html ("sliding mean 2m, sampling interval 0.5m");
    KTH paper eqs (1)-(2); fasteners paper section 5.2 (UIC 518: "must not be exceeded
    along a length of 2 m").
    """
    x = _channel("signal", signal)
    s = increasing("positions_m", positions_m, "m")
    same_length(signal=x, positions_m=s)
    w = positive("window_m", window_m, "m")
    length = s[-1] - s[0]
    # a window equal to the record within round-off is still one window
    slack = 1e-9 * max(length, w)
    if w > length + slack:
        raise ParameterError("window_m", w, f"at most the record length ({length:g} m from positions_m)", "m")
    lo, hi = s[0] + 0.5 * w, s[-1] - 0.5 * w + slack
    if step_m is None:
        centres = s[(s >= lo - slack) & (s <= hi)]
        if centres.size == 0:  # the record is shorter than one window past its first sample
            centres = np.array([lo])
    else:
        step = positive("step_m", step_m, "m")
        n = int(np.floor((hi - lo) / step)) + 1
        centres = lo + step * np.arange(max(n, 1))
    a = np.clip(centres - 0.5 * w, s[0], s[-1])
    b = np.clip(centres + 0.5 * w, s[0], s[-1])
    F = _primitive(s, x)
    return SlidingMean(position_m=centres, mean=(_primitive_at(s, x, F, b) - _primitive_at(s, x, F, a)) / w)


def en14363_percentile(values, percent: float = 99.85) -> float:
    """Percentile of a set of values (EN 14363 F2 = 99.85 %, F1 = 0.15 %).

    Parameters
    ----------
    values : array_like
        Values (e.g. the 2 m sliding means), at least one.
    percent : float
        Percentile [%], in [0, 100].

    Returns
    -------
    float
        The value below which ``percent`` % of the values lie, linear
        interpolation between order statistics (numpy's default, Hyndman-Fan
        type 7): of 0, 1, ..., 10000 the 99.85 % value is 9985.

    Notes
    -----
    The percentages are confirmed (gensys.se UIC518_tests; KTH paper); the
    interpolation rule between order statistics is assumed.

    References
    ----------
    gensys.se/course/UIC518_tests.html; ``../shared/reference/derailment_criteria.md``.
    """
    x = _channel("values", values)
    p = in_range("percent", percent, 0.0, 100.0, unit="%")
    return float(np.percentile(x, p))


def en14363_assessed_value(values, percent: float = 99.85) -> float:
    """Two-sided assessed value max(|P(100 - percent)|, |P(percent)|) of a set of values.

    Parameters
    ----------
    values : array_like
        Values (e.g. 2 m sliding means of Y/Q or Sum Y).
    percent : float
        Upper percentile [%], in [50, 100] (99.85 %: the lower one is 0.15 %).

    Returns
    -------
    float
        The larger magnitude of the two percentiles (assumed rule: the sign of
        a lateral force depends on the side and curve direction).

    References
    ----------
    gensys.se/course/UIC518_tests.html (F1 = 0.15 %, F2 = 99.85 %).
    """
    p = in_range("percent", percent, 50.0, 100.0, unit="%")
    return max(abs(en14363_percentile(values, 100.0 - p)), abs(en14363_percentile(values, p)))


def en14363_process(signal, time_s, positions_m, *, cutoff_hz: float = 20.0, window_m: float = 2.0,
                    step_m: float | None = 0.5) -> SlidingMean:
    """The EN 14363 chain before the percentile: 20 Hz low-pass, then 2 m sliding mean over position.

    Parameters
    ----------
    signal : array_like
        The channel, sampled uniformly in time.
    time_s : array_like
        Sample times [s] (uniform).
    positions_m : array_like
        Track position of each sample [m], strictly increasing.
    cutoff_hz, window_m, step_m : float
        As in :func:`en14363_lowpass` and :func:`en14363_sliding_mean`.

    Returns
    -------
    SlidingMean

    References
    ----------
    As :func:`en14363_lowpass` and :func:`en14363_sliding_mean`.
    """
    filtered = en14363_lowpass(signal, time_s, cutoff_hz)
    s = _channel("positions_m", positions_m, "m")
    same_length(signal=filtered, positions_m=s)
    return en14363_sliding_mean(filtered, s, window_m, step_m)


def en14363_yq_check(Y_N, Q_N, time_s, positions_m, *, limit: float | Limit | None = None,
                     cutoff_hz: float = 20.0, window_m: float = 2.0, step_m: float | None = 0.5,
                     percent: float = 99.85, eps_N: float = 1.0):
    """EN 14363 / UIC 518 derailment ratio (Y/Q)_2m of one wheel against 0.8.

    Parameters
    ----------
    Y_N, Q_N : array_like
        Lateral and vertical wheel-rail forces [N] of one wheel, sampled uniformly in time.
    time_s : array_like
        Sample times [s].
    positions_m : array_like
        Track position of the wheel at each sample [m], strictly increasing.
    limit : float or Limit, optional
        Limit [-]; default ``LIMITS["en14363_yq"]`` = 0.8 (curves R >= 250 m,
        confirmed). ``LIMITS["en14363_yq_small_curves"]`` (1.2, R < 250 m,
        unconfirmed) or ``LIMITS["en14363_yq_worn_flanges"]`` (0.4, fasteners
        paper) may be passed.
    cutoff_hz, window_m, step_m, percent : float
        Processing (defaults: EN 14363).
    eps_N : float
        Floor of Q [N] when forming Y/Q (see :func:`.derailment_ratio`).

    Returns
    -------
    CriterionResult
        value = two-sided 99.85 % value of the 2 m sliding means of the 20 Hz
        filtered Y/Q (formed from the raw forces), ``details`` holding the
        sliding means.

    References
    ----------
    UIC 518; EN 14363; KTH paper eq. (2) ((Y/Q)_{20 Hz, 2 m, mean, 99.85 %} <= 0.8);
    fasteners paper section 5.2; ``../shared/reference/derailment_criteria_limits.csv``.
    """
    Y = _channel("Y_N", Y_N, "N")
    Q = _channel("Q_N", Q_N, "N")
    same_length(Y_N=Y, Q_N=Q)
    yq = ratio(Y, Q, positive("eps_N", eps_N, "N"))
    sm = en14363_process(yq, time_s, positions_m, cutoff_hz=cutoff_hz, window_m=window_m, step_m=step_m)
    value_lim, status, source = _limit(limit, LIMITS["en14363_yq"])
    return result("EN 14363 (Y/Q)_2m", en14363_assessed_value(sm.mean, percent), value_lim, "-", status=status,
                  source=source, details={"sliding_mean": sm})


def track_shift_force_limit(static_wheel_load_N: float, alpha: float = 1.0) -> float:
    """Prud'homme track-shift force limit alpha (10 kN + 2 Q0 / 3) [N].

    Parameters
    ----------
    static_wheel_load_N : float
        Static wheel load Q0 [N], > 0 (half the static axle load P0 = 2 Q0).
    alpha : float
        Factor [-], in (0, 1]: 1.0 for locomotives, powered units and passenger
        vehicles, 0.85 for freight wagons (both unconfirmed; the KTH paper's
        eq. (1) has no alpha, i.e. 1.0).

    Returns
    -------
    float
        The limit [N]. The sources state it in kN: 10 + 2 Q0/3 with Q0 in kN;
        as the formula is affine, in N it is 10e3 + 2 Q0/3 with Q0 in N
        (Q0 = 80 kN: 63.33 kN).

    References
    ----------
    Prud'homme, A. (1970). La resistance de la voie aux efforts transversaux exerces par le
    materiel roulant. Revue Generale des Chemins de Fer (citation recalled; the criterion via the reference sheet).
    KTH paper (Brabie & Andersson 2009) eq. (1); ``../shared/reference/derailment_criteria.md``.
    """
    q0 = positive("static_wheel_load_N", static_wheel_load_N, "N")
    a = in_range("alpha", alpha, 0.0, 1.0, low_open=True)
    return a * (LIMITS["en14363_track_shift_constant"].value + 2.0 * q0 / 3.0)


def en14363_track_shift_force_check(sum_Y_N, time_s, positions_m, static_wheel_load_N: float, *,
                                    alpha: float = 1.0, cutoff_hz: float = 20.0, window_m: float = 2.0,
                                    step_m: float | None = 0.5, percent: float = 99.85):
    """EN 14363 / UIC 518 track-shift force (Sum Y)_2m of one wheelset against Prud'homme's limit.

    Parameters
    ----------
    sum_Y_N : array_like
        Sum of the lateral wheel-rail forces of the two wheels of a wheelset,
        Y_left + Y_right [N] (the force the wheelset puts on the track panel).
    time_s : array_like
        Sample times [s], uniform.
    positions_m : array_like
        Track position of the wheelset [m], strictly increasing.
    static_wheel_load_N : float
        Static wheel load Q0 [N].
    alpha : float
        See :func:`track_shift_force_limit` (1.0 passenger/loco, 0.85 freight; unconfirmed).
    cutoff_hz, window_m, step_m, percent : float
        Processing (defaults: EN 14363).

    Returns
    -------
    CriterionResult
        value = two-sided 99.85 % value of the 2 m sliding means of the 20 Hz
        filtered Sum Y [N]; limit [N].

    References
    ----------
    Prud'homme (1970); EN 14363; UIC 518; KTH paper eq. (1)
    ((Sum Y)_{20 Hz, 2 m, mean, 99.85 %} <= 10 + 2 Q0/3 kN).
    """
    sum_Y = _channel("sum_Y_N", sum_Y_N, "N")
    sm = en14363_process(sum_Y, time_s, positions_m, cutoff_hz=cutoff_hz, window_m=window_m, step_m=step_m)
    limit = track_shift_force_limit(static_wheel_load_N, alpha)
    status = "formula confirmed (KTH eq. 1)" + ("" if alpha == 1.0 else f"; alpha = {alpha:g} unconfirmed")
    return result("EN 14363 track-shift force (Sum Y)_2m", en14363_assessed_value(sm.mean, percent), limit, "N",
                  status=status, source="Prud'homme; " + _SOURCE, details={"sliding_mean": sm})


def wheel_unloading(Q_N, static_wheel_load_N: float) -> np.ndarray:
    """Wheel unloading dQ/Q0 = (Q0 - Q)/Q0 of one wheel, sample by sample [-].

    Parameters
    ----------
    Q_N : array_like
        Vertical wheel-rail force [N], positive in compression.
    static_wheel_load_N : float
        Static wheel load Q0 [N], > 0.

    Returns
    -------
    numpy.ndarray
        0 at the static load, 1 when the wheel has lifted (Q = 0), negative
        when the wheel is loaded above Q0.

    References
    ----------
    EN 14363 twist test (safety against derailment on twisted track), via
    ``../shared/reference/derailment_criteria.md`` (limit 0.6: recalled, unconfirmed).
    """
    q = _channel("Q_N", Q_N, "N")
    q0 = positive("static_wheel_load_N", static_wheel_load_N, "N")
    return (q0 - q) / q0


def en14363_wheel_unloading_check(Q_N, static_wheel_load_N: float, *, abscissa=None,
                                  limit: float | Limit | None = None):
    """Wheel unloading max dQ/Q0 of one wheel against EN 14363's 0.6.

    Parameters
    ----------
    Q_N : array_like
        Vertical wheel-rail force [N] (filter it first if the test calls for it).
    static_wheel_load_N : float
        Static wheel load Q0 [N].
    abscissa : array_like, optional
        Time [s] or position [m], for ``at``.
    limit : float or Limit, optional
        Default ``LIMITS["en14363_wheel_unloading"]`` = 0.6 (twist test; recalled, unconfirmed).

    Returns
    -------
    CriterionResult
        value = max dQ/Q0 [-].

    References
    ----------
    EN 14363 (twist test), UIC 530-2, via ``../shared/reference/derailment_criteria_limits.csv``.
    """
    dq = wheel_unloading(Q_N, static_wheel_load_N)
    x = optional_abscissa("abscissa", abscissa, dq.size)
    value_lim, status, source = _limit(limit, LIMITS["en14363_wheel_unloading"])
    i = int(np.argmax(dq))
    return result("EN 14363 wheel unloading dQ/Q0", dq[i], value_lim, "-", at=None if x is None else x[i],
                  status=status, source=source)


def uic518_vertical_force_check(Q_N, time_s, static_wheel_load_N: float, *, cap_N: float | None = None,
                                cutoff_hz: float = 20.0, percent: float = 99.85):
    """UIC 518 / EN 14363 maximum vertical wheel force Q against 90 kN + Q0.

    Parameters
    ----------
    Q_N : array_like
        Vertical wheel-rail force [N], uniformly sampled.
    time_s : array_like
        Sample times [s].
    static_wheel_load_N : float
        Static wheel load Q0 [N].
    cap_N : float, optional
        Upper cap of the limit [N] by speed class (160-200 kN per the reference
        sheet, unconfirmed; not applied when None).
    cutoff_hz, percent : float
        20 Hz low-pass (no sliding mean) and the 99.85 % value (gensys.se table).

    Returns
    -------
    CriterionResult
        value = 99.85 % value of the filtered Q [N]; limit = 90e3 + Q0 (or the cap) [N].

    References
    ----------
    UIC 518; EN 14363; gensys.se/course/UIC518_tests.html (Q: 20 Hz, F2 = 99.85 %);
    ``../shared/reference/derailment_criteria_limits.csv`` ("90 + Q0 kN": recalled, unconfirmed).
    """
    q = en14363_lowpass(_channel("Q_N", Q_N, "N"), time_s, cutoff_hz)
    q0 = positive("static_wheel_load_N", static_wheel_load_N, "N")
    limit = LIMITS["uic518_vertical_force_constant"].value + q0
    if cap_N is not None:
        limit = min(limit, positive("cap_N", cap_N, "N"))
    return result("UIC 518 vertical wheel force Q", en14363_percentile(q, percent), limit, "N",
                  status=LIMITS["uic518_vertical_force_constant"].status, source=_SOURCE)


def uic518_quasi_static_check(force_N, time_s, quantity: str, *, cutoff_hz: float = 20.0):
    """UIC 518 / EN 14363 quasi-static wheel force in a curve: Yqst <= 60 kN or Qqst <= 145 kN.

    Parameters
    ----------
    force_N : array_like
        Lateral (Yqst) or vertical (Qqst) wheel-rail force of one wheel [N],
        uniformly sampled over the curve section being assessed.
    time_s : array_like
        Sample times [s].
    quantity : {"Yqst", "Qqst"}
        Which quasi-static quantity.
    cutoff_hz : float
        Low-pass cut-off [Hz] (">= 20 Hz" in the gensys.se table).

    Returns
    -------
    CriterionResult
        value = |50 % value| (median) of the filtered force [N].

    References
    ----------
    UIC 518; EN 14363; gensys.se/course/UIC518_tests.html (F0 = 50 %);
    ``../shared/reference/derailment_criteria_limits.csv`` (60 kN, 145 kN: recalled, unconfirmed).
    """
    key = {"Yqst": "uic518_yqst", "Qqst": "uic518_qqst"}
    if quantity not in key:
        raise ParameterError("quantity", quantity, "one of 'Yqst', 'Qqst'")
    f = en14363_lowpass(_channel("force_N", force_N, "N"), time_s, cutoff_hz)
    lim = LIMITS[key[quantity]]
    return result(f"UIC 518 {quantity}", abs(en14363_percentile(f, 50.0)), lim.value, "N", status=lim.status,
                  source=_SOURCE)


# -- helpers ------------------------------------------------------------------

def _limit(limit, default: Limit):
    """(value, status, source) of a limit given as None (the default), a Limit, or a number."""
    if limit is None:
        return default.value, default.status, default.source
    if isinstance(limit, Limit):
        return limit.value, limit.status, limit.source
    return finite("limit", limit), "given by the caller", "caller"


def _uniform_rate(t: np.ndarray) -> float:
    dt = np.diff(t)
    mean = (t[-1] - t[0]) / (t.size - 1)
    spread = float(np.max(np.abs(dt - mean)))
    if spread > 1e-6 * mean:
        i = int(np.argmax(np.abs(dt - mean)))
        raise ParameterError("time_s", f"step {dt[i]:g} s at index {i} (mean step {mean:g} s)",
                             "uniformly sampled for the filter (resample, e.g. numpy.interp, or drop a short "
                             "final step)", "s")
    return 1.0 / mean


def _primitive(s, x):
    """Cumulative trapezoid integral of x over s at the samples."""
    return np.concatenate(([0.0], np.cumsum(0.5 * (x[1:] + x[:-1]) * np.diff(s))))


def _primitive_at(s, x, F, p):
    """Integral from s[0] to p of the piecewise-linear interpolant (exact)."""
    k = np.clip(np.searchsorted(s, p, side="right") - 1, 0, s.size - 2)
    d = p - s[k]
    slope = (x[k + 1] - x[k]) / (s[k + 1] - s[k])
    return F[k] + x[k] * d + 0.5 * slope * d * d
