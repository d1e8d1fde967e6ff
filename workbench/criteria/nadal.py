r"""Nadal's single-wheel flange-climb limit.

::

            Q (vertical wheel force, down)
            |
      Y --> O   wheel flange on the rail gauge face, contact angle beta
             \\  friction mu opposing the wheel sliding down the flange
              \\ (the wheel climbs when Y/Q exceeds the limit)

A wheel pressed against the rail by the lateral force Y and loaded by Q is in
limiting equilibrium on its flange, at contact angle beta, with the friction
force saturated at mu N and acting up the flange (the wheel slips down it,
as at a positive angle of attack), when

    (Y/Q)_lim = (tan(beta) - mu) / (1 + mu tan(beta)).

It is the lowest Y/Q at which a flange can climb (saturated creep); at small
angles of attack the creep force stays below mu N and the climbing Y/Q is
higher (``workbench.contact.flange_climb.flange_climb_lv``).

The formula is :func:`workbench.contact.flange_climb.nadal_limit`: the contact
layer's flange-climb model needs it, and criteria sit above contact, so it is
defined there once and named here as a criterion.

References
----------
M.J. Nadal, Theorie de la stabilite des locomotives, part 2: mouvement de lacet,
Annales des Mines 10 (1896) 232 (the formula); also his Locomotives a vapeur (1908),
the date used in ``../shared/reference/derailment_criteria.md``.
``../shared/reference/derailment_criteria.md`` and ``derailment_criteria_limits.csv``:
formula confirmed (Wikipedia "Nadal formula"; Marquis & Greif, JRC2011-56064),
derived values beta = 70 deg: mu = 0.36 -> 1.20, mu = 0.30 -> 1.34.
"""

from workbench.contact.flange_climb import nadal_limit

__all__ = ["nadal_limit"]
