# ---
# jupyter:
#   jupytext:
#     formats: py:percent,ipynb
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Overturning on a sharp curve, and the guard rail that prevents it
#
# Reproduction of Sun (2018), *Mitigating train derailments due to sharp curve and overspeed*,
# Front. Mech. Eng. 4:8 (`shared/papers/overturning-guard-rail-sharp-curve.txt`, "the paper";
# STUDIES.md section 3), and the paper's open question answered: which guard-rail geometries hold
# which overspeed.
#
# **The paper's set-up.** Five Australian passenger cars (Appendix A1) joined by a coupler
# (3e6 N/m longitudinal, 40e6 N/m vertical, 20e6 N m/rad roll and pitch, free yaw swing +-10 deg, then
# 40e6 N/m lateral and 20e6 N m/rad yaw), wheelsets with 5 DOF, GENSYS track (rails on track blocks),
# Kalker creep. Track: 1435 mm, tangent, 80 m transition, R 200 m left curve, 140 mm cant, no
# irregularities. Guard rail inside the low rail: K_gr = 250 MN/m, L_gb = 10 mm, H_gt = 15 mm, Hertz
# normal force F = C_H d^1.5 (eq. 1), Coulomb friction 0.3 (eq. 2).
#
# **The workbench's model** is the scenario `overturning_guard_rail` (`workbench/studies/overturning_guard_rail.py`,
# its docstring lists every element and source): the trainset `overturning_five_car`
# (`data/trainsets`, coupler `data/couplers/overturning_coupler.toml`), the car template
# `data/vehicles/australian_passenger_car.toml` (values the paper does not give are marked `assumed`
# there, each with its reason), moving track pieces under each wheelset (`data/track/standard_ballasted.toml`),
# S1002 wheels on 60E1 1:40 rails (assumed: the paper names no profiles), Hertz + Polach creep on Kalker's
# coefficients, and the guard rail of `data/obstacles/overturning_guard_rail.toml`.
#
# **Derailed** means a wheel rose so far that nothing holds it laterally: by the S1002 flange height
# (28 mm) without a guard rail; with one, until the lower edge of the wheel's back face clears the top
# of the guard-rail head (H_gt + head radius + 9.5 mm = 37.5 mm for the paper's rail), since up to there
# the head still holds the wheel and it can come back (the paper's Fig. 10 cycles). This rule was set
# from the geometry, not from the results; the guard-rail table shows the largest rise against both
# limits. The paper's derailment is an overturning: the low-rail wheels unload and lift while the
# train rolls about the high rail; the workbench reports which wheel rose, so a flange climb would
# show as a high-rail ("2") wheel.
#
# Paper values are read from `data/overturning_guard_rail/paper_targets.toml` (figure / section named)
# for the comparison table only; no workbench output is taken from them, and nothing in the model is
# fitted to them.

# %% tags=["parameters"]
QUICK = None  # None: follow WORKBENCH_QUICK; True/False to force

n_cars = 5                  # the paper's train (1: one car)
track = "flexible"          # GENSYS-like track pieces ("rigid": rails fixed to the alignment)
duration_s = 10.0           # simulated time [s] (paper: derailment at ~7.5 s)
search_kmh = (110.0, 126.0) # bisection range [km/h]: survives at the low end, derails at the high end
search_tol_kmh = 0.5        # final bracket width [km/h] (issue #8)
paper_overspeed_kmh = 119.0 # the paper's overspeed for the guard-rail run (sec. "Overturning derailment simulations")
L_gb_mm, H_gt_mm, K_gr_MN_per_m = 10.0, 15.0, 250.0   # the paper's guard rail (Fig. 6)
L_gb_small_mm = 5.0         # a tighter guard rail (see section 3)
# sensitivity of the critical speed to the uncertain (assumed) parameters: values either side of the template's
sens_cg_m = (1.60, 1.90)            # carbody cg height [m] (template 1.75, assumed)
sens_roll_MNm = (1.45, 2.95)        # secondary roll stiffness per bogie [MN m/rad] (template 2.2, assumed)
sens_friction = (0.2, 0.4)          # wheel-rail friction [-] (0.3 assumed)
# containment map: the highest speed each guard-rail geometry holds, on two planes through the paper's
# rail (L_gb x H_gt at K_gr 250 MN/m; L_gb x K_gr at H_gt 15 mm), for both head models (section 3b)
map_L_gb_mm = (2.0, 5.0, 8.0, 10.0)
map_H_gt_mm = (5.0, 15.0, 25.0)
map_K_gr_MN_per_m = (25.0, 100.0, 250.0, 1000.0)
map_heads = ("line", "box")
map_search_kmh = (100.0, 160.0)
map_tol_kmh = 1.0           # final bracket of each map search [km/h] (the sensitivity's reference: 1 km/h)
# the map runs one car; these cells are searched again with the five cars (full mode) to check that choice
map_five_car_cells = ({"guard_rail_head": "line", "L_gb_mm": 10.0, "H_gt_mm": 15.0, "K_gr_MN_per_m": 250.0},
                      {"guard_rail_head": "box", "L_gb_mm": 5.0, "H_gt_mm": 15.0, "K_gr_MN_per_m": 250.0})
sens_search_kmh = (100.0, 140.0)
workers = 2                 # process pool for the sensitivity and map searches (1: in this process)

# %%
import tempfile
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from workbench import report, studies
from workbench.config import quick_mode
from workbench.studies import overturning_guard_rail as ov
from workbench.vehicle.overturning import flexible_overturning_speed

quick = quick_mode() if QUICK is None else QUICK
if quick:
    # quick mode (CI): one car on rigid track, coarse searches; the same code, lower resolution
    n_cars, track, duration_s = 1, "rigid", 6.0
    search_tol_kmh = 4.0
    sens_cg_m, sens_roll_MNm, sens_friction = (1.90,), (), ()
    map_L_gb_mm, map_H_gt_mm, map_K_gr_MN_per_m, map_search_kmh = (5.0,), (15.0,), (250.0,), (116.0, 140.0)
    map_five_car_cells = ()
    sens_search_kmh, workers = (110.0, 130.0), 1
# the sensitivity and map searches run one car on the same track (five cars: ~10x the time per case)
side_cars = 1
base = dict(n_cars=n_cars, track=track, duration_s=duration_s)
side = dict(n_cars=side_cars, track=track, duration_s=duration_s)
pool = dict(executor="serial") if workers == 1 else dict(executor="pool", workers=workers)
work = Path(tempfile.mkdtemp(prefix="overturning_"))
t_start = time.perf_counter()
tpl = ov.vehicle_template()
qs = flexible_overturning_speed(tpl, ov.RADIUS_M, ov.CANT_M)
print(f"quick mode: {quick}; cars: {n_cars}; track: {track}")
print(f"quasi-static references (workbench.vehicle.overturning, one car): rigid-body overturning speed "
      f"{tpl.overturning_speed(ov.RADIUS_M, ov.CANT_M) * 3.6:.1f} km/h, with suspension roll and shift "
      f"{qs.speed * 3.6:.1f} km/h (mean low-rail wheel load reaches zero)")
print(f"guard rail: C_H = {ov.guard_rail_hertz_constant():.4g} N/m^1.5 (eq. 1, from the wheel radius at the "
      "back-face edge, the S1002 flange-back radius 20.5 mm and the head radius 13 mm; "
      "data/obstacles/overturning_guard_rail.toml)")

# %% [markdown]
# ## 1. Critical overturning speed
# Bisection over the speed (`workbench.studies.Bisection` through `ov.critical_speed`): `derailed`
# is False at the low end and True at the high end; the bracket is halved to `search_tol_kmh`.
# Each case stops within 0.25 s of its derailment.

# %%
crit, crit_sweep = ov.critical_speed(work / "critical", low=search_kmh[0], high=search_kmh[1],
                                     tol=search_tol_kmh, **base)
row = crit.iloc[0]
assert row["status"] == "found", crit
v_ok, v_bad = float(row["speed_kmh_low"]), float(row["speed_kmh_high"])
records = crit_sweep.results().sort_values("param.speed_kmh")
records[["param.speed_kmh", "derailed", "derailed_time_s", "derailed_wheel", "first_lift_time_s",
         "min_Q_low_rail_N", "case_wall_time_s"]]

# %%
print(f"critical speed: survives {v_ok:.2f} km/h, derails {v_bad:.2f} km/h "
      f"({len(records)} cases, {crit_sweep.wall_time_s:.0f} s)")
bad = records[records["param.speed_kmh"] == v_bad].iloc[0]
ok = records[records["param.speed_kmh"] == v_ok].iloc[0]

# %% [markdown]
# ## 2. Wheel lift and wheel-rail forces of the front bogie at the two speeds (paper Figs 8-9)
# Wheelsets 1 and 2 (front bogie of the leading car); wheels `x1` run on the low rail (left, inside
# of this left curve), `x2` on the high rail. Rise: height of the wheel's tape-circle point above its
# place on the rail (28 mm: derailed). Q: vertical wheel-rail force.

# %% tags=["nbval-ignore-output"]
ch_ok = studies.load_channels(crit_sweep.out, row["low_case_id"])
ch_bad = studies.load_channels(crit_sweep.out, row["high_case_id"])


def plot_front_bogie(ch, title, axes):
    t = ch["time_s"]
    for w, style in (("11", "C0-"), ("21", "C1-"), ("12", "C0--"), ("22", "C1--")):
        axes[0].plot(t, ch[ov.wheel_channel(w, "rise_m", n_cars=n_cars)] * 1e3, style, label=f"wheel {w}")
        axes[1].plot(t, ch[ov.wheel_channel(w, "Q_N", n_cars=n_cars)] / 1e3, style, label=f"wheel {w}")
    axes[0].axhline(ov.FLANGE_HEIGHT_M * 1e3, color="k", lw=0.8, ls=":")
    axes[0].set(ylabel="wheel rise [mm]", title=title, ylim=(-5, 3 * ov.FLANGE_HEIGHT_M * 1e3))
    axes[1].set(xlabel="time [s]", ylabel="Q [kN]")
    axes[0].legend(fontsize="small", ncol=2)


fig, axes = plt.subplots(2, 2, figsize=(12, 6), sharex=True)
plot_front_bogie(ch_ok, f"{v_ok:.2f} km/h: survives", axes[:, 0])
plot_front_bogie(ch_bad, f"{v_bad:.2f} km/h: derails ({bad['derailed_wheel']} at {bad['derailed_time_s']:.2f} s)",
                 axes[:, 1])
report.save_figure(fig, "front_bogie_lift_and_loads")

# %% [markdown]
# ## 3. The guard rail at the paper's overspeed (paper Figs 10-11)
# First with the paper's geometry (L_gb = 10 mm from the back of a *centred* wheelset's rim, H_gt =
# 15 mm), then a tighter one, inside the flange play (5 mm: the head touches while the high-rail flange
# does). Force: lateral force of the guard rail on each low-rail wheel of car 1. A run that derails
# stops within 0.25 s of it (the scenario's default): past the derailment the running contact table is
# clamped and the model has left its range.

# %%
guard_runs = {}
for label, lgb in (("paper L_gb", L_gb_mm), ("tighter L_gb", L_gb_small_mm)):
    for on in (False, True):
        key = (label, on)
        if not on and label != "paper L_gb":
            continue
        guard_runs[key] = ov.OVERTURNING_GUARD_RAIL(**base, speed_kmh=paper_overspeed_kmh, guard_rail=on,
                                                    L_gb_mm=lgb, H_gt_mm=H_gt_mm, K_gr_MN_per_m=K_gr_MN_per_m)
guard_table = pd.DataFrame([
    {"case": f"{label}, guard rail {'on' if on else 'off'}", "L_gb [mm]": L_gb_mm if label == "paper L_gb" else L_gb_small_mm,
     "derailed": r.summary["derailed"], "derailed at [s]": r.summary["derailed_time_s"],
     "wheel": r.summary["derailed_wheel"], "rise limit [mm]": r.summary["derailment_rise_limit_m"] * 1e3,
     "max rise wheel 11 [mm]": r.summary["max_rise_11_m"] * 1e3,
     **{f"max guard-rail Fy {w} [kN]": (None if r.summary[f"max_guard_rail_force_y_{w}_N"] is None
                                        else r.summary[f"max_guard_rail_force_y_{w}_N"] / 1e3) for w in ov.LOW_WHEELS}}
    for (label, on), r in guard_runs.items()])
report.save_table(guard_table, "guard_rail_runs")
guard_table

# %% tags=["nbval-ignore-output"]
fig, axes = plt.subplots(2, 2, figsize=(12, 6), sharex=True)
for col, label in enumerate(("paper L_gb", "tighter L_gb")):
    r = guard_runs[(label, True)]
    ch = r.channels
    for ws in range(1, 5):   # the low-rail wheels of car 1
        force = ov.guard_rail_channel(ch, ws, "force_y_N")
        axes[0, col].plot(ch["time_s"], ch[force].abs() / 1e3, label=f"wheel {ws}1")
        axes[1, col].plot(ch["time_s"], ch[ov.wheel_channel(f"{ws}1", "rise_m", n_cars=n_cars)] * 1e3,
                          label=f"wheel {ws}1")
    lgb = L_gb_mm if label == "paper L_gb" else L_gb_small_mm
    axes[0, col].set(ylabel="guard-rail lateral force [kN]",
                     title=f"{paper_overspeed_kmh:g} km/h, L_gb = {lgb:g} mm, H_gt = {H_gt_mm:g} mm")
    for lim in (ov.FLANGE_HEIGHT_M, r.summary["derailment_rise_limit_m"]):
        axes[1, col].axhline(lim * 1e3, color="k", lw=0.8, ls=":")
    if r.summary["derailed"]:
        axes[1, col].axvline(r.summary["derailed_time_s"], color="k", lw=0.8, ls="--")
    axes[1, col].set(xlabel="time [s]", ylabel="low-rail wheel rise [mm]", ylim=(-5, 80))
    axes[0, col].legend(fontsize="small")
report.save_figure(fig, "guard_rail_forces")

# %% [markdown]
# **Reading the guard-rail runs.** On this track a centred S1002 wheelset has about
# (1435 - 1360)/2 - 32.5 = 5 mm of flange play per side; in the curve the leading wheelset runs in
# flange contact on the high rail about 6 mm off centre, so a guard rail set 10 mm from the centred
# wheel's back is still ~4 mm away. When the low-rail wheel lifts, the wheelset rolls about its
# high-rail contact: the axle moves outward by r0 x roll, but the back of the wheel at rail level
# (where the head is) hardly moves sideways, so the head is reached late or not at all. The paper's
# wheel 111 touches its guard rail at 0.76 s, when its flange first touches the high rail (Fig. 10A
# vs Fig. 8B), which suggests its L_gb is measured with more play (another flangeway or wheel). A
# head pushes the wheel back toward the low rail at about rail height, close to the high-rail pivot,
# so its lateral force has a short lever against the roll-over; once the lower edge of the wheel's
# back face rises above the centre of the head's rounded nose, the contact normal points upward and
# the head lifts the wheel further (the guard rail is climbed). The map in section 6 shows what each
# clearance and height holds in this model.

# %% [markdown]
# ### 3b. Where the head touches the wheel, and which way its friction points
# A yawed wheelset (the leading one runs in the curve at an angle of attack, its low wheel ahead)
# meets a guard rail parallel to the track not below the axle but at the end of the chord of its back
# face at head height, ~0.15 m ahead of the axle (`guard_rail_head="line"`, the default: the head is a
# line and the wheel's yaw is followed). The wheel material there moves DOWN at about omega x 0.15 m
# (~11 m/s at 119 km/h) and forward only at V (1 - d/r0) (~1.4 m/s), so Coulomb friction against that
# slip (eq. 2 of the paper) pushes the low wheel UP: it helps it lift. A head that keeps the contact in
# the axle plane (`guard_rail_head="box"`: no lead, the slip is along the track) gives friction along
# the track, as the paper describes it (Fig. 11: the longitudinal force is 0.3 x the lateral one).
# The paper does not say where its contact point lies; the comparison below shows what that choice
# does. One car (also in full mode, to keep `make reproduce` short), the paper's overspeed.

# %%
head_runs, head_summaries = [], {}
for head in ("line", "box"):
    for lgb in (L_gb_mm, L_gb_small_mm):
        r = ov.OVERTURNING_GUARD_RAIL(**side, speed_kmh=paper_overspeed_kmh, guard_rail=True, guard_rail_head=head,
                                      L_gb_mm=lgb, H_gt_mm=H_gt_mm, K_gr_MN_per_m=K_gr_MN_per_m)
        sm = head_summaries[(head, lgb)] = r.summary
        head_runs.append({"head": head, "L_gb [mm]": lgb, "derailed": sm["derailed"],
                          "derailed at [s]": sm["derailed_time_s"],
                          "max rise wheel 11 [mm]": sm["max_rise_11_m"] * 1e3,
                          **{f"max guard-rail Fy {w} [kN]": sm[f"max_guard_rail_force_y_{w}_N"] / 1e3
                             for w in ov.LOW_WHEELS}})
head_table = pd.DataFrame(head_runs)
report.save_table(head_table, "guard_rail_head_model")
head_table

# %% [markdown]
# Measured while writing this section (one car at 119 km/h; the table above is recomputed on every
# run): with the box head and L_gb = 5 mm the car holds 119 km/h with 70 kN (flexible track) to 79 kN
# (rigid track, quick mode) on the leading low wheel (paper: ~80 kN) and 24-59 kN on the others
# (paper: ~10 kN); at L_gb = 10 mm the box head is never reached (our wheelset's flange
# play is ~5 mm); with the line head the same clearances derail the car earlier than without a guard
# rail. So the paper's result is reproduced only by a contact without the yaw lead and a clearance
# within the flange play; with the lead the friction of the guard rail works against it. Whether a
# real guard rail's friction lifts the wheel this way is worth a test-rig answer; the workbench
# keeps the geometric (line) model as its default and shows both.

# %% [markdown]
# ## 4. Paper vs workbench

# %%
mode = " (quick mode)" if quick else ""
table = ov.paper_table({"critical_kmh": (v_ok, v_bad), "derailment_time_s": bad["derailed_time_s"],
                        "guard_rail": guard_runs[("paper L_gb", True)].summary,
                        "box_head": head_summaries[("box", L_gb_small_mm)]},
                       set_up=f"{n_cars} car(s), {track} track{mode}", one_car_set_up=f"1 car, {track} track{mode}")
report.save_table(table, "paper_vs_workbench")
table

# %% [markdown]
# ## 5. Sensitivity of the critical speed to the uncertain parameters
# One search per value (one car, same track), the other parameters at the template's values.
# The template's own result is the reference row.

# %%
reference = {"carbody_cg_height_m": ov.PARAMETERS["carbody_cg_height_m"].default}   # the template's values
sens_space = studies.Cases([reference] + [{"carbody_cg_height_m": v} for v in sens_cg_m]
                           + [{"secondary_roll_stiffness_MNm_per_rad": v} for v in sens_roll_MNm]
                           + [{"friction": v} for v in sens_friction])
sens, sens_sweep = ov.critical_speed(work / "sensitivity", low=sens_search_kmh[0], high=sens_search_kmh[1],
                                     tol=max(search_tol_kmh, 1.0), outer=sens_space, **pool, **side)
show = [c for c in ("param.carbody_cg_height_m", "param.secondary_roll_stiffness_MNm_per_rad", "param.friction")
        if c in sens.columns]
sens_table = sens[show + ["status", "speed_kmh_low", "speed_kmh_high"]].copy()
sens_table["critical, bracket middle [km/h]"] = 0.5 * (sens_table["speed_kmh_low"] + sens_table["speed_kmh_high"])
sens_table["change vs template [km/h]"] = (sens_table["critical, bracket middle [km/h]"]
                                          - sens_table["critical, bracket middle [km/h]"].iloc[0])
report.save_table(sens_table, "sensitivity")
sens_table

# %% [markdown]
# ## 6. Beyond the paper: what each guard rail holds (containment map)
# For each guard-rail geometry (`ov.containment_cells`: L_gb x H_gt at K_gr = 250 MN/m, and L_gb x K_gr
# at H_gt = 15 mm, for both head models of section 3b): the highest speed at which the car survives with
# the guard rail, by bisection (`ov.containment_map`, one car). `< low` means it derails already at the
# low end of the range (the guard rail holds nothing there), `>= high` that it survives the whole range.
# Each search ends in a bracket [highest speed survived, lowest derailed); the guard rail's effect on the
# critical speed compares it with the bracket of the same set-up without a guard rail (section 5, first
# row): `raises` / `lowers` only where the two brackets do not overlap (`ov.compare_brackets`), the change
# of the bracket middles known to the stated resolution.

# %%
# one car, no guard rail: (highest speed survived, lowest derailed)
reference_kmh = (float(sens_table["speed_kmh_low"].iloc[0]), float(sens_table["speed_kmh_high"].iloc[0]))
cells = ov.containment_cells(map_L_gb_mm, map_H_gt_mm, map_K_gr_MN_per_m, heads=map_heads,
                             H_gt_for_K_gr_mm=H_gt_mm, K_gr_for_H_gt_MN_per_m=K_gr_MN_per_m)
cmap_df, cmap_sweep = ov.containment_map(work / "containment", cells, low=map_search_kmh[0],
                                         high=map_search_kmh[1], tol=max(search_tol_kmh, map_tol_kmh),
                                         reference_kmh=reference_kmh, **pool, **side)
axes_cols = [f"param.{a}" for a in ov.MAP_AXES]
held = cmap_df[axes_cols + ["status", "evaluations", "held", "held_kmh", "derails_kmh", "effect",
                            "change_vs_no_guard_rail_kmh", "change_resolution_kmh"]].rename(
    columns={"held_kmh": "highest speed held [km/h]", "derails_kmh": "lowest derailed [km/h]",
             "effect": "effect on the critical speed", "change_vs_no_guard_rail_kmh": "change vs no guard rail [km/h]",
             "change_resolution_kmh": "change resolution +- [km/h]"})
report.save_table(held, "containment_map")
print(f"{len(cells)} guard-rail geometries, {len(cmap_sweep.results())} runs, {cmap_sweep.wall_time_s:.0f} s; "
      f"one car without a guard rail survives {reference_kmh[0]:.2f} and derails at {reference_kmh[1]:.2f} km/h")
for head, h in held.groupby("param.guard_rail_head", sort=False):
    eff = h["effect on the critical speed"].value_counts()
    best = h.loc[h["highest speed held [km/h]"].fillna(-np.inf).idxmax()]
    print(f"'{head}' head, {len(h)} geometries: raises the critical speed in {eff.get('raises', 0)}, lowers it "
          f"in {eff.get('lowers', 0)}, no change within the brackets in {eff.get('none within the brackets', 0)}; "
          f"best: L_gb {best['param.L_gb_mm']:g} mm, H_gt {best['param.H_gt_mm']:g} mm, "
          f"K_gr {best['param.K_gr_MN_per_m']:g} MN/m holds {best['held']} km/h")
held

# %% tags=["nbval-ignore-output"]
if len(held) > 1:
    heads = list(dict.fromkeys(held["param.guard_rail_head"]))
    fig, axes = plt.subplots(2, len(heads), figsize=(6 * len(heads), 8), squeeze=False)
    val = "highest speed held [km/h]"
    for col, head in enumerate(heads):
        h = held[held["param.guard_rail_head"] == head]
        plane = h[h["param.K_gr_MN_per_m"] == K_gr_MN_per_m]
        piv = plane.pivot(index="param.H_gt_mm", columns="param.L_gb_mm", values=val)
        txt = plane.pivot(index="param.H_gt_mm", columns="param.L_gb_mm", values="held")
        ax = axes[0, col]
        im = ax.pcolormesh(range(piv.shape[1] + 1), range(piv.shape[0] + 1), piv.values, cmap="viridis",
                           vmin=map_search_kmh[0], vmax=map_search_kmh[1])
        ax.set_xticks(np.arange(piv.shape[1]) + 0.5, [f"{c:g}" for c in piv.columns])
        ax.set_yticks(np.arange(piv.shape[0]) + 0.5, [f"{i:g}" for i in piv.index])
        for i in range(piv.shape[0]):
            for j in range(piv.shape[1]):
                ax.text(j + 0.5, i + 0.5, txt.values[i, j], ha="center", va="center",
                        color="k" if np.isnan(piv.values[i, j]) else "w")
        ax.set(xlabel="L_gb [mm]", ylabel="H_gt [mm]",
               title=f"'{head}' head, K_gr = {K_gr_MN_per_m:g} MN/m: highest speed held [km/h]")
        fig.colorbar(im, ax=ax)
        ax = axes[1, col]
        line = h[h["param.H_gt_mm"] == H_gt_mm]
        for lgb, g in line.groupby("param.L_gb_mm"):
            g = g.sort_values("param.K_gr_MN_per_m")
            ax.semilogx(g["param.K_gr_MN_per_m"], g[val], "o-", label=f"L_gb {lgb:g} mm")
        ax.axhline(reference_kmh[0], color="k", lw=0.8, ls="--", label="no guard rail")
        ax.set(xlabel="K_gr [MN/m]", ylabel="highest speed held [km/h]", ylim=map_search_kmh,
               title=f"'{head}' head, H_gt = {H_gt_mm:g} mm (missing points: < {map_search_kmh[0]:g})")
        ax.legend(fontsize="small")
    fig.tight_layout()
    report.save_figure(fig, "containment_map")

# %% [markdown]
# **Reading the map** (full mode, as measured while writing this section; the tables above are
# recomputed on every run and win where they differ). With the box head the guard rail raises the
# critical speed wherever its head is reached before the low wheel lifts, the more the tighter the
# clearance (L_gb 2 mm: about +10 km/h) and the higher the head (H_gt 25 mm holds more than 5 mm); at
# L_gb = 10 mm it is never reached and changes nothing. With the line head no geometry raises it: the
# tighter the clearance, the earlier the head's upward friction (section 3b) lifts the leading low
# wheel, and the lower the critical speed (L_gb 2-5 mm: about -10 to -14 km/h). Between 100 and
# 1000 MN/m the support stiffness moves the held speed by about 1-2 km/h (a stiffer box head holds a
# little more); a soft support (25 MN/m) lets the line head give way and lowers its harm. So the paper's
# closing question has two answers, one per contact model: which one holds for a real guard rail is the
# question of where its contact lies and which way its friction points.

# %% [markdown]
# ### 6b. Does the one-car map hold for the five cars?
# The map runs one car (five cars cost ~10x per case). Two of its cells, the paper's rail with the line
# head and the tighter rail with the box head, are searched again with the paper's five cars (full mode
# only), beside the critical speeds without a guard rail of both set-ups (sections 1 and 5).
# Measured while writing (the table below is recomputed and wins): without a guard rail the two agree
# within the brackets; with one the five cars hold about 1 km/h (line head, L_gb 10 mm) to 3 km/h (box
# head, L_gb 5 mm) less than one car (why, through the couplers, is not examined here). So the map's
# values are an upper estimate for the train; its ranking of the geometries is what carries over.

# %%
def bracket_row(label, one, five):
    """One row of the check: brackets (highest survived, lowest derailed) of one car and of five cars."""
    row = {"set-up": label, "one car: survived [km/h]": one[0], "one car: derailed [km/h]": one[1],
           "five cars: survived [km/h]": five[0], "five cars: derailed [km/h]": five[1]}
    c = ov.compare_brackets(five[0], five[1], one)
    row.update({"five cars - one car [km/h]": c["change_kmh"], "resolution +- [km/h]": c["resolution_kmh"],
                "five cars vs one car": {"raises": "higher", "lowers": "lower"}.get(c["effect"], c["effect"])})
    return row


check_rows = [bracket_row("no guard rail", reference_kmh, (v_ok, v_bad) if n_cars == 5 else (np.nan, np.nan))]
if map_five_car_cells:
    five, five_sweep = ov.containment_map(work / "containment_five_cars", list(map_five_car_cells),
                                          low=map_search_kmh[0], high=map_search_kmh[1],
                                          tol=max(search_tol_kmh, map_tol_kmh), **pool, **base)
    for _, r in five.iterrows():
        cell = {a: r[f"param.{a}"] for a in ov.MAP_AXES}
        one = cmap_df[np.logical_and.reduce([cmap_df[f"param.{a}"] == v for a, v in cell.items()])]
        one_bracket = (one["held_kmh"].iloc[0], one["derails_kmh"].iloc[0]) if len(one) else (np.nan, np.nan)
        check_rows.append(bracket_row(", ".join(f"{a} {v}" for a, v in cell.items()), one_bracket,
                                      (r["held_kmh"], r["derails_kmh"])))
    print(f"five-car searches: {len(five_sweep.results())} runs, {five_sweep.wall_time_s:.0f} s")
else:
    print("quick mode: the five-car check of the map is skipped")
five_car_check = pd.DataFrame(check_rows)
report.save_table(five_car_check, "containment_map_five_car_check")
five_car_check

# %% [markdown]
# ## 7. What moves the critical speed, and where each value comes from
#
# | choice | value | source |
# |---|---|---|
# | track: radius, cant, transition, gauge | 200 m, 140 mm, 80 m, 1435 mm | paper, Fig. 5 |
# | masses, primary / secondary vertical stiffness, secondary damping, wheel radius, wheelbase, bogie centres | Table A1 | paper, Appendix A1 |
# | coupler | 3e6 N/m, 40e6 N/m, 20e6 N m/rad, +-10 deg | paper, sec. 2 |
# | carbody cg height | 1.75 m | assumed (typical coach 1.6-1.9 m); sensitivity above |
# | secondary roll stiffness (anti-roll bar 1.5 MN m/rad + springs) | 2.2 MN m/rad per bogie | assumed; sensitivity above |
# | secondary lateral bumpstop | 40 mm free play, progressive | assumed |
# | wheel / rail profiles, back-to-back | S1002 / 60E1 1:40, 1360 mm | assumed (the paper names none) |
# | wheel-rail friction | 0.3 | assumed; sensitivity above |
# | creep law | Polach on Kalker's coefficients | the paper: Kalker |
# | track pieces | data/track/standard_ballasted.toml | assumed public values (the paper gives none) |
# | guard rail L_gb, H_gt, K_gr, mu | 10 mm, 15 mm, 250 MN/m, 0.3 | paper, Fig. 6, eqs. 1-2 |
# | guard-rail head radius (for C_H) | 13 mm | assumed (60E1 gauge corner) |
# | derailment criterion | wheel rise 28 mm | S1002 flange height (the paper's criterion is not stated) |
#
# All `assumed` values are in the data files with their reasons; none was adjusted toward the
# paper's 118 / 119 km/h.

# %%
print(f"notebook compute time: {time.perf_counter() - t_start:.0f} s")

# %% [markdown]
# ## Explore
# Pick a case and press **Run**: one car on the chosen track (a few seconds); nothing runs until then.
# The head model (section 3b) starts at `box`, the one that holds the paper's overspeed at L_gb = 5 mm.
# A derailing case stops within 0.25 s of its derailment.

# %% tags=["nbval-ignore-output"]
import ipywidgets as widgets


def explore(speed_kmh=paper_overspeed_kmh, guard_rail=True, L_gb_mm=L_gb_small_mm, H_gt_mm=H_gt_mm,
            guard_rail_head="box"):
    r = ov.OVERTURNING_GUARD_RAIL(n_cars=1, track=track, duration_s=duration_s, speed_kmh=speed_kmh,
                                  guard_rail=bool(guard_rail), L_gb_mm=L_gb_mm, H_gt_mm=H_gt_mm,
                                  guard_rail_head=guard_rail_head)
    fig, axes = plt.subplots(2, 1, figsize=(10, 5), sharex=True)
    ch = r.channels
    for w in ("11", "21", "31", "41"):
        axes[0].plot(ch["time_s"], ch[ov.wheel_channel(w, "rise_m", n_cars=1)] * 1e3, label=f"wheel {w}")
        force = ov.guard_rail_channel(ch, int(w[0]), "force_y_N")
        if force is not None:
            axes[1].plot(ch["time_s"], ch[force].abs() / 1e3, label=f"wheel {w}")
    axes[0].axhline(ov.FLANGE_HEIGHT_M * 1e3, color="k", lw=0.8, ls=":")
    axes[0].set(ylabel="low-rail wheel rise [mm]", title=f"{speed_kmh:g} km/h, derailed: {r.summary['derailed']}")
    axes[1].set(xlabel="time [s]", ylabel="guard-rail lateral force [kN]")
    axes[0].legend(fontsize="small")
    plt.show()


widgets.interact_manual(explore,
                        speed_kmh=widgets.FloatSlider(value=paper_overspeed_kmh, min=100, max=160, step=1),
                        guard_rail=widgets.Checkbox(value=True),
                        L_gb_mm=widgets.FloatSlider(value=L_gb_small_mm, min=0, max=20, step=0.5),
                        H_gt_mm=widgets.FloatSlider(value=H_gt_mm, min=0, max=40, step=1),
                        guard_rail_head=widgets.Dropdown(options=["line", "box"], value="box"));
