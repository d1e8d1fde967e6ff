"""Column layouts of the flat arrays that the obstacle records fill and the compiled contact code reads.

* feature table, one row per feature (``ObstacleSet.tables[0]``): ``F_*``, ``N_FCOL``;
* candidate table, one row per candidate (``CandidateSet.table``): ``C_*``, ``N_CCOL``;
* ballast parameter vector (``ObstacleSet.tables[6]``): ``B_*``, ``N_BCOL``;
* meta vector (``ObstacleSet.tables[4]``): ``M_*``;
* contact slots of one candidate (:func:`~workbench.contact.obstacles.new_contact_state`): ``SLOT_*``;
* output row of one candidate (:func:`~workbench.contact.obstacles.candidate_forces`): ``OUT_NAMES``,
  ``OUT_*``, ``N_OUT``.

Lengths in m, forces in N, moments in N m, energies in J, powers in W, as the output names say.
"""

# -- feature table ------------------------------------------------------------------------------
FEATURE_KINDS = ("box", "plane", "line")
KIND_BOX, KIND_PLANE, KIND_LINE = 0, 1, 2
LAW_KINDS = ("lankarani_nikravesh", "flores", "linear", "guard_rail")
LAW_LN, LAW_FLORES, LAW_LINEAR, LAW_GUARD = 0, 1, 2, 3

(F_KIND, F_S0, F_S1, F_Y0, F_Y1, F_Z0, F_Z1, F_RADIUS, F_PS, F_PY, F_PZ, F_NS, F_NY, F_NZ, F_DEPTH,
 F_LAW, F_K, F_N, F_E, F_C, F_MU, F_VMIN, F_VFRIC, F_GROUP, F_INDEX, F_KSUP) = range(26)
N_FCOL = 26
"""Feature-table columns; ``F_KSUP`` is the support stiffness of a ``guard_rail`` law [N/m] (0 for the others)."""

# -- candidate table ----------------------------------------------------------------------------
(C_BODY, C_PX, C_PY, C_PZ, C_AX, C_AY, C_AZ, C_R, C_H, C_RHO, C_BALLAST) = range(11)
N_CCOL = 11

# -- ballast parameter vector -------------------------------------------------------------------
(B_ON, B_ZS, B_HALF_LEN, B_SHOULDER, B_SLOPE, B_WIDTH, B_C, B_E, B_VMIN, B_MU, B_VFRIC, B_RHO, B_CD,
 B_RMIN) = range(14)
N_BCOL = 14

# -- meta vector --------------------------------------------------------------------------------
M_MAX_SHORT, M_N_FEATURES, M_N_GROUPS = range(3)

# -- contact state slots ------------------------------------------------------------------------
MAX_ACTIVE = 8
"""Simultaneous contacts one candidate can hold (a wheel touches at most ~3: sleeper, fastener, rail)."""
SLOT_FEATURE, SLOT_V0, SLOT_TOUCHED, SLOT_EVENT, SLOT_FORCE = range(5)
N_SLOT = 5

# -- output row of one candidate ----------------------------------------------------------------
OUT_NAMES = ("force_s_N", "force_y_N", "force_z_N", "moment_s_N_m", "moment_y_N_m", "moment_z_N_m",
             "force_x_global_N", "force_y_global_N", "force_z_global_N",
             "moment_x_global_N_m", "moment_y_global_N_m", "moment_z_global_N_m",
             "s_m", "y_m", "z_m", "max_penetration_m", "n_active", "normal_force_sum_N",
             "elastic_energy_J", "ballast_sinkage_m", "ballast_force_s_N", "ballast_force_y_N",
             "ballast_force_z_N", "slot_overflow", "deepest_feature", "lowest_point_z_m", "dissipated_power_W")
(OUT_FS, OUT_FY, OUT_FZ, OUT_MS, OUT_MY, OUT_MZ, OUT_FXG, OUT_FYG, OUT_FZG, OUT_MXG, OUT_MYG, OUT_MZG,
 OUT_S, OUT_Y, OUT_Z, OUT_MAX_PEN, OUT_N_ACTIVE, OUT_NORMAL_SUM, OUT_ENERGY, OUT_SINKAGE, OUT_BFS, OUT_BFY,
 OUT_BFZ, OUT_OVERFLOW, OUT_DEEPEST, OUT_LOWEST_Z, OUT_DISS) = range(len(OUT_NAMES))
# OUT_DISS: power the candidate's forces take out of the bodies beyond the rate of OUT_ENERGY [W]:
# hysteresis (F_n - K delta^n) ddelta, friction, and the ballast's non-elastic terms at the body's material
# velocity (the engine's energy bookkeeping, workbench.solve.elements.obstacle, reads it)
N_OUT = len(OUT_NAMES)
