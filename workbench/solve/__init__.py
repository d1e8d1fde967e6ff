"""Engine core: rigid bodies in a global frame, force elements over flat tables, compiled integrators.

Architecture (decided for issue 4; the vehicle and the wheel-rail contact build on it)
-------------------------------------------------------------------------------------
Bodies
    Rigid, 6 DOF, in a GLOBAL inertial frame (x forward, y left, z up): CoM
    position r, unit quaternion q (body -> global), CoM velocity v (global)
    and angular velocity omega (body axes); Newton-Euler
    ``m dv/dt = F``, ``I domega/dt + omega x I omega = M``,
    ``dq/dt = q (x) (0, omega) / 2`` (derivations/rigid_body.py, generated
    kernels). Why: exact kinematics for any large motion (metres of lateral
    excursion, tens of degrees of yaw, roll past overturning, wheelset spin),
    no singularity, no track-frame terms in the equations. Track-relative
    quantities come from projecting a body onto the alignment (warm-started
    Newton, :func:`workbench.track.track_project`) where an element needs
    them. Quaternion drift: renormalised after every step.
System
    :class:`SystemBuilder` collects bodies, curves, elements and events in
    Python; :meth:`SystemBuilder.build` compiles them into a frozen
    :class:`System`: flat ``int64``/``float64`` tables, one pair per element
    type (attachment bodies, points in body frames, parameters, curve ids),
    plus name tables. The ground is body -1 (a fixed extra slot); a ground
    point can follow the track at a body's projected arc length (track
    springs). Tabulated characteristics are piecewise-linear with strictly
    increasing x, linearly extrapolated or clamped (:mod:`.curves`).
Right-hand side
    One numba function over the flat System (:mod:`.rhs`): a body pass, one
    loop per element table (relative displacement and velocity of the two
    attachment points in the frame of body i by default, or body j, global,
    track; characteristic; equal and opposite forces and moments on both
    bodies), then Newton-Euler. No Python objects, no allocation per
    evaluation; scratch arrays are allocated once per run.
Extension point
    A further element type (a containment wall, a guidance contact) is one
    module under :mod:`.elements` that owns its whole contract (named
    columns, outputs, event parameters, compiled ``evaluate``, public
    ``add``) plus one entry in :data:`.elements.ELEMENT_TYPES`; the System
    record, the run scratch and the element loop of the right-hand side are
    generated from that list (:mod:`.codegen`, ``python -m derivations
    dispatch``); empty tables cost one loop test.
Integrators
    Compiled fixed-step RK4 and adaptive Dormand-Prince 5(4) (:mod:`.integrate`).
    Steps land on output and event times; events switch any element state
    without leaving compiled code; divergence (NaN, runaway energy, step-size
    collapse) raises :class:`DivergenceError` with names and the channels so
    far. No semi-implicit method: measured, it would be slower at equal
    accuracy (see "Why no semi-implicit method" in :mod:`.integrate` and
    benchmarks/bench_engine_core.py).
Energy
    Kinetic + gravity + elastic energy of the conservative element parts +
    dissipated work (integrated as a state) - work of moving supports +
    energy removed by events is the channel ``energy_balance_J``, constant up
    to the integration error.

Public API
----------
``SystemBuilder(alignment=None, gravity=...)`` with ``add_body``, ``add_curve``,
``add_spring_damper``, ``add_two_stage_spring``, ``add_bumpstop``,
``add_series_spring_damper``, ``add_yaw_damper``, ``add_anti_roll_bar``,
``add_traction_rod``, ``add_friction``, ``add_wheel_rail``, ``add_obstacle_contact`` (track-mounted
features against candidate points on bodies: sleepers, fasteners, ballast, guard rails),
``add_screw_coupler``, ``add_buffer_pair``, ``add_overturning_coupler``, ``add_centre_coupler``,
``add_drawbar`` (inter-vehicle elements on the generated kernels of ``derivations/``), ``add_event``
(trigger: time, body x, body track s, or an element output crossing a threshold; action: deactivate,
activate, set a parameter, record), ``build``;
``run(system, t_end, method=..., ...) -> RunResult``; ``evaluate(system, state)``;
``quaternion_from_euler``; :class:`DivergenceError`.
"""

from .builder import System, SystemBuilder, quaternion_from_euler
from .curves import two_stage_characteristic
from .evaluation import Evaluation, evaluate
from .run import DivergenceError, RunResult, output_times, run

__all__ = ["DivergenceError", "Evaluation", "RunResult", "System", "SystemBuilder", "evaluate", "output_times",
           "quaternion_from_euler", "run", "two_stage_characteristic"]
