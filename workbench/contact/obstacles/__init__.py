"""Post-derailment contact: track-mounted obstacle features against candidate contact shapes on bodies.

One mechanism for everything a derailed wheel (or a low-reaching part of a bogie) can strike: a
table of **features** in track coordinates (sleepers, fastenings, rail heads, walls, guard-rail
heads, the KTH guidance rectangles) and a table of **candidates** fixed on bodies (rounded points,
tori, cylinders), the penetration of each candidate into the features near it evaluated at every
step; a ballast bed acts below the ballast surface. Devices that add features (the guard rail)
live in :mod:`workbench.devices`.

Modules, in the order the data flows:

==================== ==============================================================================
``layout``           column layouts of the flat tables (``F_*``, ``C_*``, ``B_*``, ``SLOT_*``, ``OUT_*``)
``laws``             :class:`ContactLaw`, :class:`BallastLaw`, the compiled laws (:func:`series_hertz_split`)
``features``         :class:`BoxFeature`, :class:`PlaneFeature`, :class:`LineFeature`, :func:`feature`
``candidates``       :class:`ContactCandidate`, :class:`CandidateSet`, wheel and flange-back candidates
``obstacle_set``     :class:`ObstacleSet` (features and ballast as flat tables), :func:`new_contact_state`
``narrow_phase``     compiled gap, normal, contact point and gap gradients of each feature shape
``forces``           :func:`candidate_forces` (compiled, track frame), :func:`evaluate_candidate`
``global_frame``     :func:`global_to_track`, :func:`obstacle_forces` (bodies in global coordinates)
``parameter_files``  :func:`read_parameter_sections` for ``data/obstacles/*.toml``
``track_obstacles``  :class:`ObstacleParameters`, :func:`load_obstacle_parameters`, :func:`track_obstacles`,
                     :func:`guidance_rail_features`
==================== ==============================================================================

Conventions: track coordinates (s, y, z), s the plan arc length of the foot point on the
centreline, z = 0 the top-of-rail plane, y in that plane positive to the left; vectors resolved in
the track frame of :func:`workbench.track.alignment.track_rotation`. Forces act on the candidate;
normal forces are never tensile. The geometry, the choices behind it and the derivation of the gap
gradients: ``docs/physics/obstacle_contact.md``.

References
----------
Santelia, Bruni, Corradi et al., post-derailment multibody model with a-priori candidate contact
points (ETR500 trainset, DCW and guard rails), ref. 17 of the ETR500 paper in ``../shared/papers``.
Brabie, D., Andersson, E. (2009). On minimizing derailment risks and consequences for passenger
trains at higher speeds. Proc. IMechE F 223, 543-566 (secs. 3.1, 3.3.2).
Lankarani, H.M., Nikravesh, P.E. (1990). J. Mech. Des. 112, 369-376; Flores, P. et al. (2011).
Multibody Syst. Dyn. 25, 357-375.
"""

from .candidates import (CandidateSet, ContactCandidate, FlangeBackGeometry, WheelGeometry, flange_back_candidate,
                         flange_back_geometry, wheel_candidates)
from .features import BoxFeature, LineFeature, PlaneFeature, feature
from .forces import candidate_forces, evaluate_candidate
from .global_frame import N_WORK, global_to_track, obstacle_forces
from .laws import BallastLaw, ContactLaw, guard_rail_energy, guard_rail_force, series_hertz_split
from .layout import (B_C, B_CD, B_E, B_HALF_LEN, B_MU, B_ON, B_RHO, B_RMIN, B_SHOULDER, B_SLOPE, B_VFRIC, B_VMIN,
                     B_WIDTH, B_ZS, C_AX, C_AY, C_AZ, C_BALLAST, C_BODY, C_H, C_PX, C_PY, C_PZ, C_R, C_RHO, F_C,
                     F_DEPTH, F_E, F_GROUP, F_INDEX, F_K, F_KIND, F_KSUP, F_LAW, F_MU, F_N, F_NS, F_NY, F_NZ, F_PS,
                     F_PY, F_PZ, F_RADIUS, F_S0, F_S1, F_VFRIC, F_VMIN, F_Y0, F_Y1, F_Z0, F_Z1, FEATURE_KINDS,
                     KIND_BOX, KIND_LINE, KIND_PLANE, LAW_FLORES, LAW_GUARD, LAW_KINDS, LAW_LINEAR, LAW_LN,
                     M_MAX_SHORT, M_N_FEATURES, M_N_GROUPS, MAX_ACTIVE, N_BCOL, N_CCOL, N_FCOL, N_OUT, N_SLOT,
                     OUT_BFS, OUT_BFY, OUT_BFZ, OUT_DEEPEST, OUT_DISS, OUT_ENERGY, OUT_FS, OUT_FXG, OUT_FY, OUT_FYG,
                     OUT_FZ, OUT_FZG, OUT_LOWEST_Z, OUT_MAX_PEN, OUT_MS, OUT_MXG, OUT_MY, OUT_MYG, OUT_MZ, OUT_MZG,
                     OUT_N_ACTIVE, OUT_NAMES, OUT_NORMAL_SUM, OUT_OVERFLOW, OUT_S, OUT_SINKAGE, OUT_Y, OUT_Z,
                     SLOT_EVENT, SLOT_FEATURE, SLOT_FORCE, SLOT_TOUCHED, SLOT_V0)
from .obstacle_set import ObstacleSet, new_contact_state
from .parameter_files import ObstacleParameterFileError, parameter_file, read_parameter_sections
from .track_obstacles import (FastenerEnvelope, ObstacleParameters, RailHeadBox, SleeperBody,
                              available_obstacle_parameters, guidance_rail_features, load_obstacle_parameters,
                              track_obstacles)

__all__ = [
    # records: laws, features, candidates, sets, parameter sets
    "ContactLaw", "BallastLaw", "BoxFeature", "PlaneFeature", "LineFeature", "feature",
    "ContactCandidate", "CandidateSet", "WheelGeometry", "wheel_candidates",
    "FlangeBackGeometry", "flange_back_geometry", "flange_back_candidate",
    "ObstacleSet", "new_contact_state",
    "SleeperBody", "FastenerEnvelope", "RailHeadBox", "ObstacleParameters", "load_obstacle_parameters",
    "available_obstacle_parameters", "track_obstacles", "guidance_rail_features",
    "ObstacleParameterFileError", "parameter_file", "read_parameter_sections",
    # compiled entry points
    "candidate_forces", "evaluate_candidate", "global_to_track", "obstacle_forces", "N_WORK",
    "series_hertz_split", "guard_rail_force", "guard_rail_energy",
    # table layouts (layout.py)
    "FEATURE_KINDS", "KIND_BOX", "KIND_PLANE", "KIND_LINE",
    "LAW_KINDS", "LAW_LN", "LAW_FLORES", "LAW_LINEAR", "LAW_GUARD",
    "F_KIND", "F_S0", "F_S1", "F_Y0", "F_Y1", "F_Z0", "F_Z1", "F_RADIUS", "F_PS", "F_PY", "F_PZ", "F_NS", "F_NY",
    "F_NZ", "F_DEPTH", "F_LAW", "F_K", "F_N", "F_E", "F_C", "F_MU", "F_VMIN", "F_VFRIC", "F_GROUP", "F_INDEX",
    "F_KSUP", "N_FCOL",
    "C_BODY", "C_PX", "C_PY", "C_PZ", "C_AX", "C_AY", "C_AZ", "C_R", "C_H", "C_RHO", "C_BALLAST", "N_CCOL",
    "B_ON", "B_ZS", "B_HALF_LEN", "B_SHOULDER", "B_SLOPE", "B_WIDTH", "B_C", "B_E", "B_VMIN", "B_MU", "B_VFRIC",
    "B_RHO", "B_CD", "B_RMIN", "N_BCOL",
    "M_MAX_SHORT", "M_N_FEATURES", "M_N_GROUPS",
    "MAX_ACTIVE", "SLOT_FEATURE", "SLOT_V0", "SLOT_TOUCHED", "SLOT_EVENT", "SLOT_FORCE", "N_SLOT",
    "OUT_NAMES", "N_OUT", "OUT_FS", "OUT_FY", "OUT_FZ", "OUT_MS", "OUT_MY", "OUT_MZ", "OUT_FXG", "OUT_FYG", "OUT_FZG",
    "OUT_MXG", "OUT_MYG", "OUT_MZG", "OUT_S", "OUT_Y", "OUT_Z", "OUT_MAX_PEN", "OUT_N_ACTIVE", "OUT_NORMAL_SUM",
    "OUT_ENERGY", "OUT_SINKAGE", "OUT_BFS", "OUT_BFY", "OUT_BFZ", "OUT_OVERFLOW", "OUT_DEEPEST", "OUT_LOWEST_Z",
    "OUT_DISS",
]
