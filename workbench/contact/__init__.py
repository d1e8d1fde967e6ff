"""Wheel-rail and impact contact: profiles, contact geometry, normal and creep forces, impact laws, obstacles.

Modules: ``profiles`` (wheel and rail profiles), ``geometry`` (contact tables),
``conicity``, ``hertz`` (elliptical Hertz contact), ``creep`` (Kalker, Polach,
Shen-Hedrick-Elkins, FASTSIM), ``steady`` (one wheelset at a prescribed state), ``flange_climb`` (Nadal's
limit and the quasi-static climbing L/V of one wheel), ``yaw`` (3-D contact
search of a yawed wheelset: how much the zero-yaw tables miss), ``impact`` (Lankarani-Nikravesh and
Flores impact laws, Hertz point contact with regularized Coulomb friction) and the package
``obstacles`` (post-derailment contact: track-mounted features -- sleepers, fastenings, rails, walls,
guard-rail heads -- against candidate shapes on bodies, and the ballast bed; one module per job,
listed in its docstring; physics in ``docs/physics/obstacle_contact.md``). Devices that add
obstacle features, such as the guard rail, are the higher layer :mod:`workbench.devices`.

Conventions of this layer (beyond the workbench's SI / x-forward-y-left-z-up):

* Profile frame, wheels and rails alike: y positive toward the field side, z up,
  metres. Wheels: y = 0 at the tape circle, z = -(r - r0), flange back face at
  y = -0.070 m. Built-in rails: upright, y = 0 on the rail axis, z = 0 at the
  crown. The right-hand wheel and rail are the mirror images of the left.
* Profile curvature is positive where the profile is convex (as ``hertz`` expects).
* Contact slots per wheel: 0 tread, 1 flange root, 2 flange.
* Tangential forces act on the wheel, from the rail, in the contact-patch frame
  (x rolling, z from rail into wheel, y = z x x); creepages are wheel material
  velocity minus rail material velocity over the rolling speed.
* Impact laws: penetration delta > 0 in contact, ddelta > 0 approaching; normal
  forces are >= 0 (no tension).
"""
