r"""Fastener failure: consecutive failed fasteners lower the local lateral stiffness of the flexible track.

::

     s:   ... | | | x x x x x | | | ...     x failed fastener (rail seat), | intact
     k_y(s) ----\___________/----          local lateral rail support (exp-weighted, flexible.local_rail_support)
                ^ events at s_m: the moving track piece's lateral spring takes k_y(s_m + ds/2)

The flexible track of :func:`workbench.vehicle.assemble.build_vehicle` is a
moving track piece per wheelset with ONE lateral block spring, the lateral
rail spring k_yrt of one rail in series with the ground spring k_ytt. Its
stiffness is a constant of the element: the track piece does not read the
per-position fastener state by itself. The hook used here (no engine
change): the local support along s is computed once in Python with
:func:`workbench.track.flexible.local_rail_support` (per-fastener values of
a :class:`workbench.track.structure.TrackStructure` with the failed
fasteners, weighted over the rail's influence length), sampled every
``step`` metres over the failed stretch and an influence window on either
side, and written into each block's lateral spring by s-events on its
wheelset (``k_y`` and ``c_y`` of ``track_piece_<k>_lateral``, the rail value
in series with the ground value as at build), back to the intact values
after the stretch. The stiffness is thus piecewise constant in s with steps
of ``step`` (default a quarter sleeper spacing); each step is booked as
event energy in the run's energy balance.

assumed: the lumped lateral spring stands for the failed rail, i.e. the rail
that carries the flange force (the build's "flange force carried by one
rail"); in a curve that is the high rail. The vertical support is not
changed (the failed-fasteners study, Table 4: vertical track stiffness
unchanged with up to 7 failed fasteners, ``failed_vertical_factor`` = 1).

References
----------
Failed-fasteners study (``/work/shared/papers/failed-fasteners-curved-track.txt``), sec. 4 and Table 4;
:mod:`workbench.track.flexible` (weighting); :mod:`workbench.track.structure` (fastener states).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import params as _p
from ..track.flexible import load_track_parameters
from ..vehicle.placement import kelvin_in_series
from ._common import check_s, check_target, initial_s, prefix_of

RAILS = ("left", "right")


@dataclass(frozen=True)
class FastenerFailure:
    """Consecutive failed fasteners on one rail from ``s_start`` [m], over ``length`` [m] or ``count`` sleepers.

    Parameters
    ----------
    s_start : float
        Arc length [m] where the failed stretch begins (first failed sleeper: the first at s >= s_start).
    length : float, optional
        Length [m] of the stretch (sleepers with s_start <= s_i < s_start + length fail); or
    count : int, optional
        number of consecutive failed fasteners.
    rail : {"left", "right"}
        Rail whose fasteners fail.
    step : float, optional
        Sampling step of the stiffness schedule along s [m], > 0; default a quarter of the sleeper spacing.
    """

    s_start: float
    length: float | None = None
    count: int | None = None
    rail: str = "left"
    step: float | None = None

    def __post_init__(self):
        _p.finite("s_start", self.s_start, "m")
        if (self.length is None) == (self.count is None):
            raise _p.ParameterError("length/count", (self.length, self.count), "exactly one of length [m] or count")
        if self.length is not None:
            _p.positive("length", self.length, "m")
        if self.count is not None and (isinstance(self.count, bool) or not isinstance(self.count, int)
                                       or self.count < 1):
            raise _p.ParameterError("count", self.count, "an integer >= 1 (failed fasteners)")
        _p.choice("rail", self.rail, RAILS)
        if self.step is not None:
            _p.positive("step", self.step, "m")

    def structure(self, track_parameters="standard_ballasted"):
        """The sleepers around the stretch with its fasteners failed (a TrackStructure), and the parameter set."""
        tp = load_track_parameters(track_parameters)
        piece, sp = tp.track_piece, tp.sleeper.spacing
        n = self.count if self.count is not None else int(np.ceil(self.length / sp)) + 1
        margin = piece.window_half_width + 2.0 * sp
        st = tp.structure(self.s_start - margin, self.s_start + n * sp + margin)
        if self.length is not None:
            failed = st.fail_over(self.s_start, self.length, self.rail)
        else:
            first = int(np.searchsorted(st.positions, self.s_start - 1e-12))
            failed = st.fail_consecutive(first, self.count, self.rail)
        return failed, tp

    def schedule(self, track_parameters="standard_ballasted"):
        """Piecewise-constant lateral block stiffness along s: (s_m [m], k_y [N/m], c_y [N s/m]) arrays.

        From s_m on (to s_{m+1}) the block spring takes the local support at the interval midpoint, the
        failed rail's k_yrt, c_yrt in series with the ground k_ytt, c_ytt; the last entry is the intact value.
        """
        failed, tp = self.structure(track_parameters)
        piece = tp.track_piece
        bad = failed.positions[~failed.intact[:, 0 if self.rail == "left" else 1]]
        if bad.size == 0:
            raise _p.ParameterError("length", self.length, "long enough to contain a sleeper "
                                    f"(spacing {tp.sleeper.spacing:g} m)", "m")
        step = self.step if self.step is not None else tp.sleeper.spacing / 4.0
        lo, hi = bad[0] - piece.window_half_width, bad[-1] + piece.window_half_width
        s = np.arange(lo, hi + 0.5 * step, step)
        mid = s[:-1] + 0.5 * step
        sup = piece.local_support(failed, mid)[:, 0 if self.rail == "left" else 1]
        k = np.empty(s.size)
        c = np.empty(s.size)
        for m in range(mid.size):
            k[m], c[m] = kelvin_in_series(sup[m, 0], sup[m, 1], piece.ground_lateral_stiffness,
                                          piece.ground_lateral_damping)
        k[-1], c[-1] = kelvin_in_series(piece.rail_lateral_stiffness, piece.rail_lateral_damping,
                                        piece.ground_lateral_stiffness, piece.ground_lateral_damping)
        return s, k, c

    def apply(self, builder, names, template=None, *, track_parameters="standard_ballasted") -> dict:
        """Add the stiffness schedule as s-events to every track piece of a vehicle on flexible track.

        ``track_parameters`` must be the set the vehicle was built with. Returns ``{"events": (...),
        "schedule": (s, k_y, c_y)}``.
        """
        check_target(builder, names)
        if not names.track_pieces:
            raise _p.ParameterError("track", "rigid", "a vehicle built with track='flexible' (the failed "
                                    "fasteners act on the moving track pieces)")
        s, k, c = self.schedule(track_parameters)
        check_s("s_start", self.s_start, builder.alignment)
        check_s("fastener stretch end", s[-1], builder.alignment)
        pre = prefix_of(names)
        events = []
        for ws, piece in zip(names.wheelsets, names.track_pieces):
            if s[0] <= initial_s(builder, ws):
                raise _p.ParameterError("s_start", self.s_start, f"far enough ahead of {ws} that its influence "
                                        f"window (from s = {s[0]:.3f} m) is ahead of the start", "m")
            for m in range(s.size):
                for par, val in (("k_y", k[m]), ("c_y", c[m])):
                    events.append(builder.add_event(f"{pre}fastener_{piece[len(pre):]}_{m}_{par}",
                                                    element=f"{piece}_lateral", action="set", parameter=par,
                                                    value=float(val), body=ws, s=float(s[m])))
        return {"events": tuple(events), "schedule": (s, k, c)}
