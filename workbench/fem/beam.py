"""Straight Euler-Bernoulli beams with St Venant torsion, and a rail on discrete fasteners.

The element is generated from ``derivations/euler_bernoulli_beam.py`` (kernels
``beam_stiffness``, ``beam_mass``, ``beam_load``, ``beam_shape_functions``,
``beam_clamped_point_deflection``); this module meshes a straight beam, builds
the global matrices with :mod:`workbench.fem.assembly`, and offers a rail on
discrete elastic fasteners with a static point-load solution and natural modes.

Degrees of freedom and signs
----------------------------
Three per node, global DOF = ``3 * node + local``:

====== ===== ============================================================
local  name  meaning
====== ===== ============================================================
0      v     displacement in the bending plane [m] (lateral: +y, to the left)
1      theta bending rotation dv/dx [rad] (about +z for lateral bending)
2      phi   torsion angle [rad], right-handed about +x (the beam axis)
====== ===== ============================================================

A force on ``v`` is in N, a moment on ``theta`` in N m, a torque on ``phi``
in N m. Bending and torsion are uncoupled (shear centre at the centroid): a
lateral force applied at a height h [m] above the shear centre adds the torque
T = -h P. The same element serves vertical bending when the section's ``I``
is the second moment about the horizontal axis (``load_rail_section(...,
bending="vertical")``); then v is the vertical displacement.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sps

from .. import kernels
from .. import params as _p
from .assembly import add_springs, assemble_matrix, assemble_vector, natural_modes, solve_static

DOFS_PER_NODE = 3
COMPONENTS = {"v": 0, "theta": 1, "phi": 2}
BENDINGS = ("lateral", "vertical")
MOTIONS = ("all", "bending", "torsion")


class RailFileError(_p.DataFileError):
    """A rail section file of ``data/rails`` that cannot be used (names the file and the entry)."""

    what = "rail section file"
    noun = "rail section"


# each rail value with its quantity; the file is in SI, so only the SI unit is allowed and nothing is converted.
# Entries may carry a `status`; other sections of the file (J_alternative, mass_per_length) are not read.
_RAIL_SCHEMA = _p.Table({key: _p.Value(q, units=(_p.SI_UNIT[q],), also=("status",)) for key, q in (
    ("E", "pressure"), ("G", "pressure"), ("rho", "density"), ("A", "area"), ("I_lateral", "second moment of area"),
    ("I_vertical", "second moment of area"), ("J", "second moment of area"))}, extra="ignore")


@dataclass(frozen=True)
class BeamSection:
    """Material and cross-section of a uniform straight beam (SI units).

    Parameters
    ----------
    E : float
        Young's modulus [Pa].
    G : float
        Shear modulus [Pa].
    A : float
        Cross-section area [m^2].
    I : float
        Second moment of area for bending in the modelled plane [m^4] (about
        the vertical axis, I_z, for lateral bending of a rail).
    J : float
        St Venant torsion constant [m^4].
    rho : float
        Density [kg/m^3].
    I_p : float or None
        Polar moment of area about the shear centre [m^4], for the torsional
        inertia rho I_p per unit length (I_y + I_z when the shear centre is
        the centroid). Only the mass matrix needs it: ``None`` (not given)
        allows static analysis and makes any modal request fail naming I_p.
    source : str
        Where the values come from (a data file, a data sheet, ``assumed``).

    All values must be finite and > 0; a bad one raises
    :class:`workbench.params.ParameterError` naming it.
    """

    E: float
    G: float
    A: float
    I: float
    J: float
    rho: float
    I_p: float | None = None
    source: str = "given by the caller"

    def __post_init__(self):
        for name, unit in (("E", "Pa"), ("G", "Pa"), ("A", "m^2"), ("I", "m^4"), ("J", "m^4"), ("rho", "kg/m^3")):
            object.__setattr__(self, name, _p.positive(name, getattr(self, name), unit))
        if self.I_p is not None:
            object.__setattr__(self, "I_p", _p.positive("I_p", self.I_p, "m^4"))

    @property
    def bending_stiffness_Nm2(self) -> float:
        """E I [N m^2]."""
        return self.E * self.I

    @property
    def torsional_stiffness_Nm2(self) -> float:
        """G J [N m^2]."""
        return self.G * self.J

    @property
    def mass_per_length_kg_per_m(self) -> float:
        """rho A [kg/m]."""
        return self.rho * self.A

    def _require_I_p(self) -> float:
        if self.I_p is None:
            raise _p.ParameterError("I_p", None, "given (finite and > 0) to build the mass matrix: the polar "
                                    "moment of area about the shear centre, e.g. I_y + I_z", "m^4")
        return self.I_p


# ---------------------------------------------------------------------------------------------------------------
# meshing and global matrices


def _check_nodes(node_x) -> np.ndarray:
    x = np.asarray(node_x, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise _p.ParameterError("node_x", node_x, "a 1-D array of at least 2 node positions", "m")
    if not np.all(np.isfinite(x)):
        raise _p.ParameterError("node_x", node_x, "finite positions (no NaN or inf)", "m")
    h = np.diff(x)
    if np.any(h <= 0.0):
        i = int(np.flatnonzero(h <= 0.0)[0])
        raise _p.ParameterError("node_x", node_x, f"strictly increasing (node_x[{i + 1}] = {x[i + 1]!r} <= "
                                f"node_x[{i}] = {x[i]!r})", "m")
    return x


def element_dofs(n_nodes: int) -> np.ndarray:
    """Global DOF numbers of the elements of a chain of ``n_nodes`` nodes, shape (n_nodes - 1, 6)."""
    first = DOFS_PER_NODE * np.arange(n_nodes - 1)
    return first[:, None] + np.arange(2 * DOFS_PER_NODE)[None, :]


def _element_matrices(kernel_name: str, params_of_length, lengths: np.ndarray) -> np.ndarray:
    function = kernels.get(kernel_name).function
    out = np.empty((lengths.size, 2 * DOFS_PER_NODE, 2 * DOFS_PER_NODE))
    for e, h in enumerate(lengths):
        function(*params_of_length(float(h)), out[e])
    return out


def beam_stiffness_matrix(section: BeamSection, node_x) -> sps.csr_matrix:
    """Global stiffness matrix of a straight beam through the nodes ``node_x``.

    Parameters
    ----------
    section : BeamSection
        Material and section (E, I, G, J are used).
    node_x : (n,) array_like
        Strictly increasing node positions along the beam [m].

    Returns
    -------
    K : (3n, 3n) scipy.sparse.csr_matrix
        Stiffness [N/m, N, N m per DOF pair], DOF order ``3 * node + (v, theta, phi)``,
        no supports.

    References
    ----------
    J. S. Przemieniecki, Theory of Matrix Structural Analysis, McGraw-Hill, 1968, ch. 5.
    """
    x = _check_nodes(node_x)
    s = section
    k_el = _element_matrices("beam_stiffness", lambda h: (s.E, s.I, s.G, s.J, h), np.diff(x))
    return assemble_matrix(DOFS_PER_NODE * x.size, element_dofs(x.size), k_el)


def beam_mass_matrix(section: BeamSection, node_x) -> sps.csr_matrix:
    """Global consistent mass matrix of a straight beam through the nodes ``node_x``.

    Translational inertia rho A (no rotary inertia of the section in bending)
    and torsional inertia rho I_p per unit length; ``section.I_p`` must be given.

    Parameters
    ----------
    section : BeamSection
        Material and section (rho, A, I_p are used).
    node_x : (n,) array_like
        Strictly increasing node positions along the beam [m].

    Returns
    -------
    M : (3n, 3n) scipy.sparse.csr_matrix
        Mass [kg, kg m, kg m^2 per DOF pair], DOF order as :func:`beam_stiffness_matrix`.

    References
    ----------
    J. S. Przemieniecki, Theory of Matrix Structural Analysis, McGraw-Hill, 1968, ch. 11.
    """
    x = _check_nodes(node_x)
    s = section
    I_p = s._require_I_p()
    m_el = _element_matrices("beam_mass", lambda h: (s.rho, s.A, I_p, h), np.diff(x))
    return assemble_matrix(DOFS_PER_NODE * x.size, element_dofs(x.size), m_el)


def beam_matrices(section: BeamSection, node_x) -> tuple[sps.csr_matrix, sps.csr_matrix]:
    """Global stiffness and consistent mass matrices ``(K, M)`` of a straight beam.

    See :func:`beam_stiffness_matrix` and :func:`beam_mass_matrix` (which needs ``section.I_p``).

    References
    ----------
    J. S. Przemieniecki, Theory of Matrix Structural Analysis, McGraw-Hill, 1968, ch. 5 and 11.
    """
    return beam_stiffness_matrix(section, node_x), beam_mass_matrix(section, node_x)


def beam_load_vector(node_x, q=0.0, t=0.0) -> np.ndarray:
    """Consistent nodal load of a uniform (or element-wise uniform) line load and distributed torque.

    The section does not enter: the consistent load depends only on the shape functions.

    Parameters
    ----------
    node_x : (n,) array_like
        Strictly increasing node positions [m].
    q : float or (n - 1,) array_like
        Line load in the +v direction [N/m], one value or one per element.
    t : float or (n - 1,) array_like
        Distributed torque about +x [N m/m], one value or one per element.

    Returns
    -------
    f : (3n,) ndarray
        Nodal forces [N] and moments/torques [N m].

    References
    ----------
    R. D. Cook et al., Concepts and Applications of Finite Element Analysis, 4th ed., Wiley, 2002, ch. 2.
    """
    x = _check_nodes(node_x)
    n_el = x.size - 1
    qs, ts = (_per_element(name, value, n_el, unit) for name, value, unit in (("q", q, "N/m"), ("t", t, "N m/m")))
    function = kernels.get("beam_load").function
    f_el = np.empty((n_el, 2 * DOFS_PER_NODE))
    for e, h in enumerate(np.diff(x)):
        function(qs[e], ts[e], float(h), f_el[e])
    return assemble_vector(DOFS_PER_NODE * x.size, element_dofs(x.size), f_el)


def _per_element(name: str, value, n: int, unit: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(n, _p.finite(name, float(arr), unit))
    if arr.shape != (n,):
        raise _p.ParameterError(name, value, f"one number or one per element ({n} values)", unit)
    for i, v in enumerate(arr):
        _p.finite(f"{name}[{i}]", float(v), unit)
    return arr


def point_load(n_dof: int, node: int, component: str, value: float) -> np.ndarray:
    """Load vector with a single nodal force or moment.

    Parameters
    ----------
    n_dof : int
        Number of global DOFs (3 per node).
    node : int
        Node index.
    component : {"v", "theta", "phi"}
        ``"v"``: force [N] along +v; ``"theta"``: bending moment [N m];
        ``"phi"``: torque [N m] about +x.
    value : float
        Magnitude [N or N m].

    Returns
    -------
    f : (n_dof,) ndarray
    """
    _p.choice("component", component, tuple(COMPONENTS))
    n_nodes = n_dof // DOFS_PER_NODE
    if isinstance(node, bool) or not isinstance(node, (int, np.integer)) or not 0 <= node < n_nodes:
        raise _p.ParameterError("node", node, f"an integer node index in [0, {n_nodes - 1}]")
    f = np.zeros(n_dof)
    f[DOFS_PER_NODE * int(node) + COMPONENTS[component]] = _p.finite("value", value)
    return f


def _locate(x_nodes: np.ndarray, x: float) -> tuple[int, float]:
    """Element index and distance from its first node [m] of the position x (inside the mesh)."""
    e = int(np.clip(np.searchsorted(x_nodes, x, side="right") - 1, 0, x_nodes.size - 2))
    return e, x - x_nodes[e]


def point_load_at(node_x, x_m: float, force_N: float = 0.0, torque_Nm: float = 0.0) -> np.ndarray:
    """Consistent nodal load of a point force and torque anywhere along the beam.

    The force enters through the Hermite shape functions and the torque
    through the linear ones of the element that holds ``x_m``; for a load
    between nodes the nodal solution stays exact (the nodal values of an
    Euler-Bernoulli beam with a consistent load are exact).

    Parameters
    ----------
    node_x : (n,) array_like
        Strictly increasing node positions [m].
    x_m : float
        Position of the load [m], within [node_x[0], node_x[-1]].
    force_N : float
        Force along +v [N].
    torque_Nm : float
        Torque about +x [N m].

    Returns
    -------
    f : (3n,) ndarray

    References
    ----------
    R. D. Cook et al., Concepts and Applications of Finite Element Analysis, 4th ed., Wiley, 2002, ch. 2.
    """
    x = _check_nodes(node_x)
    xm = _p.in_range("x_m", x_m, float(x[0]), float(x[-1]), unit="m")
    P, T = _p.finite("force_N", force_N, "N"), _p.finite("torque_Nm", torque_Nm, "N m")
    e, a = _locate(x, xm)
    Nv, Nphi = kernels.get("beam_shape_functions")(a, x[e + 1] - x[e])
    f = np.zeros(DOFS_PER_NODE * x.size)
    f[element_dofs(x.size)[e]] = P * Nv + T * Nphi
    return f


# ---------------------------------------------------------------------------------------------------------------
# a rail (or guard rail) on discrete elastic fasteners


@dataclass(frozen=True, eq=False)
class StaticResponse:
    """Static response of a beam on supports to a point load.

    Attributes
    ----------
    x_m : (n,) ndarray
        Node positions [m].
    deflection_m : (n,) ndarray
        Displacement v along +v (lateral: +y, to the left) [m].
    rotation_rad : (n,) ndarray
        Bending rotation dv/dx [rad].
    twist_rad : (n,) ndarray
        Torsion angle about +x [rad].
    support_x_m : (s,) ndarray
        Support (fastener) positions [m].
    support_force_N : (s,) ndarray
        Force of the rail on each fastener along +v [N] (k_lateral v); the
        fastener pushes the rail back with the opposite force. Sums to the
        applied force.
    support_torque_Nm : (s,) ndarray
        Torque of the rail on each fastener about +x [N m] (k_torsion phi).
    load_x_m : float
        Position of the load [m].
    force_N, torque_Nm : float
        Applied force along +v [N] and torque about +x [N m].
    deflection_at_load_m, twist_at_load_rad : float
        Exact v [m] and phi [rad] under the load, also between nodes.
    """

    x_m: np.ndarray
    deflection_m: np.ndarray
    rotation_rad: np.ndarray
    twist_rad: np.ndarray
    support_x_m: np.ndarray
    support_force_N: np.ndarray
    support_torque_Nm: np.ndarray
    load_x_m: float
    force_N: float
    torque_Nm: float
    deflection_at_load_m: float
    twist_at_load_rad: float

    @property
    def stiffness_at_load_N_per_m(self) -> float:
        """Force over deflection under the load [N/m] (the track's point stiffness there)."""
        if self.deflection_at_load_m == 0.0:
            raise ValueError(f"no deflection under the load (force_N = {self.force_N!r}): stiffness undefined")
        return self.force_N / self.deflection_at_load_m


@dataclass(frozen=True, eq=False)
class Modes:
    """Natural modes of a beam on supports, ascending frequency.

    Attributes
    ----------
    frequencies_hz : (m,) ndarray
        Natural frequencies [Hz].
    x_m : (n,) ndarray
        Node positions [m].
    deflection : (n, m) ndarray
        v of each mode at the nodes (mass-normalised: Phi^T M Phi = 1).
    rotation : (n, m) ndarray
        theta of each mode at the nodes (same normalisation).
    twist : (n, m) ndarray
        phi of each mode at the nodes (same normalisation).
    kind : tuple of str
        ``"bending"`` (in the beam's plane: lateral for a rail section loaded
        with ``bending="lateral"``) or ``"torsion"`` per mode,
        from where its kinetic energy is; bending and torsion are uncoupled, so
        a mode is one or the other unless two frequencies coincide.
    shapes : (3n, m) ndarray
        The mode shapes over all DOFs (order ``3 * node + (v, theta, phi)``).
    """

    frequencies_hz: np.ndarray
    x_m: np.ndarray
    deflection: np.ndarray
    rotation: np.ndarray
    twist: np.ndarray
    kind: tuple
    shapes: np.ndarray


@dataclass(frozen=True, eq=False)
class BeamOnSupports:
    """A straight beam on discrete elastic supports (rail on fasteners); build with :func:`beam_on_discrete_supports`.

    Attributes
    ----------
    section : BeamSection
        Material and section.
    x_m : (n,) ndarray
        Node positions [m], from 0 to the beam length.
    support_nodes : (s,) ndarray of int
        Node index of each support.
    k_lateral_N_per_m, k_rotation_Nm_per_rad, k_torsion_Nm_per_rad : (s,) ndarray
        Spring of each support on v, theta and phi.
    stiffness : scipy.sparse.csr_matrix
        Global stiffness with the support springs [N/m, N, N m].
    mass : scipy.sparse.csr_matrix or None
        Global consistent mass (None when ``section.I_p`` is not given).
    """

    section: BeamSection
    x_m: np.ndarray
    support_nodes: np.ndarray
    k_lateral_N_per_m: np.ndarray
    k_rotation_Nm_per_rad: np.ndarray
    k_torsion_Nm_per_rad: np.ndarray
    stiffness: sps.csr_matrix
    mass: sps.csr_matrix | None

    @property
    def length_m(self) -> float:
        """Beam length [m]."""
        return float(self.x_m[-1])

    @property
    def support_x_m(self) -> np.ndarray:
        """Support positions [m]."""
        return self.x_m[self.support_nodes]

    @property
    def n_dof(self) -> int:
        """Number of global DOFs (3 per node)."""
        return DOFS_PER_NODE * self.x_m.size

    def _dofs(self, component: str) -> np.ndarray:
        return DOFS_PER_NODE * np.arange(self.x_m.size) + COMPONENTS[component]

    def _check_restrained(self, part: str) -> None:
        """Raise LinAlgError when the supports leave a rigid motion of ``part`` free.

        The beam itself resists every motion but the rigid ones (v = c0 + c1 x
        in bending, phi = c in torsion), so the loaded part is a mechanism
        exactly when the support springs give one of them no energy. Checked
        here because a sparse LU of a singular K can return finite garbage.
        """
        xs = self.support_x_m
        if part == "torsion":
            if not np.any(self.k_torsion_Nm_per_rad > 0.0):
                raise np.linalg.LinAlgError("torsion is a mechanism: no support has k_torsion > 0, so a torque "
                                            "turns the beam freely")
            return
        kv, kr = self.k_lateral_N_per_m, self.k_rotation_Nm_per_rad
        # spring energy of v = c0 + c1 x, theta = c1: c^T S c; restrained iff S is positive definite
        S = np.array([[kv.sum(), (kv * xs).sum()], [(kv * xs).sum(), (kv * xs**2).sum() + kr.sum()]])
        if not (S[0, 0] > 0.0 and np.linalg.det(S) > 1e-12 * np.trace(S) ** 2):
            raise np.linalg.LinAlgError("bending is a mechanism: the supports leave a rigid translation or "
                                        "rotation free (need k_lateral > 0 at two supports, or at one support "
                                        "with k_rotation > 0)")

    def solve_point_load(self, x_m: float, force_N: float = 0.0, torque_Nm: float = 0.0) -> StaticResponse:
        """Static response to a force along +v and a torque about +x at the position ``x_m``.

        Bending and torsion are solved separately (they are uncoupled), and
        only when loaded, so a beam without torsional supports still takes a
        lateral load. Nodal values are exact; the values under the load are
        exact too, also between nodes (interpolation plus the element's
        clamped response, see ``derivations/euler_bernoulli_beam.py``).

        Parameters
        ----------
        x_m : float
            Load position [m], in [0, length].
        force_N : float
            Force along +v [N] (lateral: +y, to the left).
        torque_Nm : float
            Torque about +x [N m] (a lateral force P at height h above the
            shear centre adds -h P).

        Returns
        -------
        StaticResponse

        Raises
        ------
        numpy.linalg.LinAlgError
            When the loaded part is a mechanism (e.g. a torque and no torsional support).

        References
        ----------
        R. D. Cook et al., Concepts and Applications of Finite Element Analysis, 4th ed., Wiley, 2002, ch. 2.
        """
        x = self.x_m
        f = point_load_at(x, x_m, force_N, torque_Nm)
        u = np.zeros(self.n_dof)
        bending = np.concatenate([self._dofs("v"), self._dofs("theta")])
        torsion = self._dofs("phi")
        # solve_static reads the load on the free DOFs only, so each solve sees its own part of f
        if force_N != 0.0:
            self._check_restrained("bending")
            u += solve_static(self.stiffness, f, fixed=torsion)
        if torque_Nm != 0.0:
            self._check_restrained("torsion")
            u += solve_static(self.stiffness, f, fixed=bending)
        v, theta, phi = (u[self._dofs(c)] for c in COMPONENTS)
        e, a = _locate(x, float(x_m))
        h = x[e + 1] - x[e]
        Nv, Nphi = kernels.get("beam_shape_functions")(a, h)
        s = self.section
        v_c, phi_c = kernels.get("beam_clamped_point_deflection")(a, force_N, torque_Nm, s.E, s.I, s.G, s.J, h)
        u_el = u[element_dofs(x.size)[e]]
        nodes = self.support_nodes
        return StaticResponse(
            x_m=x.copy(), deflection_m=v, rotation_rad=theta, twist_rad=phi,
            support_x_m=x[nodes], support_force_N=self.k_lateral_N_per_m * v[nodes],
            support_torque_Nm=self.k_torsion_Nm_per_rad * phi[nodes],
            load_x_m=float(x_m), force_N=float(force_N), torque_Nm=float(torque_Nm),
            deflection_at_load_m=float(Nv @ u_el + v_c), twist_at_load_rad=float(Nphi @ u_el + phi_c),
        )

    def modes(self, n_modes: int = 10, motion: str = "all") -> Modes:
        """Lowest natural modes.

        Parameters
        ----------
        n_modes : int
            Number of modes, >= 1.
        motion : {"all", "bending", "torsion"}
            ``"bending"`` keeps only bending modes (phi held at zero),
            ``"torsion"`` only torsion modes (v, theta held), ``"all"`` both,
            merged by frequency.

        Returns
        -------
        Modes

        References
        ----------
        R. D. Cook et al., Concepts and Applications of Finite Element Analysis, 4th ed., Wiley, 2002, ch. 11.
        """
        _p.choice("motion", motion, MOTIONS)
        if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) or n_modes < 1:
            raise _p.ParameterError("n_modes", n_modes, "an integer >= 1")
        if self.mass is None:
            self.section._require_I_p()
        bending = np.concatenate([self._dofs("v"), self._dofs("theta")])
        torsion = self._dofs("phi")
        fixed = {"all": (), "bending": torsion, "torsion": bending}[motion]
        freq, shapes = natural_modes(self.stiffness, self.mass, int(n_modes), fixed=fixed)
        bending_mass = self.mass[bending][:, bending] @ shapes[bending]
        bending_share = np.einsum("ij,ij->j", shapes[bending], bending_mass)
        kind = tuple("bending" if share > 0.5 else "torsion" for share in bending_share)
        v, theta, phi = (shapes[self._dofs(c)] for c in COMPONENTS)
        return Modes(frequencies_hz=freq, x_m=self.x_m.copy(), deflection=v, rotation=theta, twist=phi,
                     kind=kind, shapes=shapes)


def _support_stiffness(name: str, value, n_supports: int, unit: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(n_supports, _p.non_negative(name, float(arr), unit))
    if arr.shape != (n_supports,):
        raise _p.ParameterError(name, value, f"one number or one per support ({n_supports} values)", unit)
    for i, k in enumerate(arr):
        _p.non_negative(f"{name}[{i}]", float(k), unit)
    return arr.copy()


def support_positions(length: float, spacing: float, first_support: float = 0.0) -> np.ndarray:
    """Support positions ``first_support + i * spacing`` that lie within [0, length].

    Parameters
    ----------
    length : float
        Beam length [m], > 0.
    spacing : float
        Support spacing [m], in (0, length].
    first_support : float
        Position of the first support [m], in [0, length].

    Returns
    -------
    x : (s,) ndarray
        Support positions [m], ascending.
    """
    length = _p.positive("length", length, "m")
    spacing = _p.in_range("spacing", spacing, 0.0, length, low_open=True, unit="m")
    first = _p.in_range("first_support", first_support, 0.0, length, unit="m")
    # the 1e-9 keeps a support that lands on the far end despite rounding of (length - first) / spacing
    n = int(math.floor((length - first) / spacing + 1e-9)) + 1
    return np.minimum(first + spacing * np.arange(n), length)


def beam_on_discrete_supports(section: BeamSection, length: float, spacing: float, k_lateral, k_rotation=0.0,
                              k_torsion=0.0, elements_per_bay: int = 2, first_support: float = 0.0) -> BeamOnSupports:
    """A straight beam with free ends on discrete elastic supports, e.g. a rail on its fasteners.

    Supports stand at ``first_support + i * spacing`` within [0, length];
    every support is a node, each bay between two supports has
    ``elements_per_bay`` equal elements, and an end overhang is meshed with
    elements no longer than ``spacing / elements_per_bay``. Each support is a
    spring to ground on v, theta and phi.

    Parameters
    ----------
    section : BeamSection
        Material and section (see :func:`load_rail_section`).
    length : float
        Beam length [m], > 0.
    spacing : float
        Support (fastener, sleeper) spacing [m], in (0, length].
    k_lateral : float or (s,) array_like
        Support stiffness on v [N/m], >= 0; one value, or one per support
        (a failed fastener is a zero).
    k_rotation : float or (s,) array_like
        Support stiffness on theta [N m/rad], >= 0 (rotational restraint of
        the fastener about the bending axis).
    k_torsion : float or (s,) array_like
        Support stiffness on phi [N m/rad], >= 0 (rail roll restraint).
    elements_per_bay : int
        Elements between two supports, >= 1.
    first_support : float
        Position of the first support [m], in [0, length].

    Returns
    -------
    BeamOnSupports

    Notes
    -----
    A 30 m rail on 0.6 m spacing with 2 elements per bay has 303 DOFs; the
    static solution and 10 modes take milliseconds once the kernels are compiled.

    References
    ----------
    J. S. Przemieniecki, Theory of Matrix Structural Analysis, McGraw-Hill, 1968, ch. 5 and 11.
    """
    if not isinstance(section, BeamSection):
        raise _p.ParameterError("section", section, "a BeamSection")
    s_x = support_positions(length, spacing, first_support)
    length, spacing = float(length), float(spacing)
    if isinstance(elements_per_bay, bool) or not isinstance(elements_per_bay, (int, np.integer)) \
            or elements_per_bay < 1:
        raise _p.ParameterError("elements_per_bay", elements_per_bay, "an integer >= 1")
    h_max = spacing / int(elements_per_bay)
    breaks = np.unique(np.concatenate([[0.0], s_x, [length]]))
    pieces = [np.array([0.0])]
    for x0, x1 in zip(breaks[:-1], breaks[1:]):
        # the 1e-9 keeps a full bay at elements_per_bay elements despite rounding
        n_el = max(1, math.ceil((x1 - x0) / h_max - 1e-9))
        pieces.append(np.linspace(x0, x1, n_el + 1)[1:])
    x = np.concatenate(pieces)
    support_nodes = np.searchsorted(x, s_x)
    n = s_x.size
    k_v = _support_stiffness("k_lateral", k_lateral, n, "N/m")
    k_r = _support_stiffness("k_rotation", k_rotation, n, "N m/rad")
    k_t = _support_stiffness("k_torsion", k_torsion, n, "N m/rad")
    base = DOFS_PER_NODE * support_nodes
    K = add_springs(beam_stiffness_matrix(section, x), np.concatenate([base, base + 1, base + 2]),
                    np.concatenate([k_v, k_r, k_t]))
    M = beam_mass_matrix(section, x) if section.I_p is not None else None
    return BeamOnSupports(section=section, x_m=x, support_nodes=support_nodes, k_lateral_N_per_m=k_v,
                          k_rotation_Nm_per_rad=k_r, k_torsion_Nm_per_rad=k_t, stiffness=K, mass=M)


# ---------------------------------------------------------------------------------------------------------------
# rail sections from data/rails/


def rail_names() -> list[str]:
    """Rail profiles with a section file in ``data/rails/``, sorted."""
    return _p.available("rails")


def load_rail_section(name: str = "60E1", bending: str = "lateral") -> BeamSection:
    """Beam section of a rail profile from ``data/rails/<name>.toml``.

    Parameters
    ----------
    name : str
        Rail profile (file stem in ``data/rails/``), e.g. ``"60E1"``.
    bending : {"lateral", "vertical"}
        Which bending the beam models: ``"lateral"`` takes I = I_z (about the
        vertical axis, rail bending sideways), ``"vertical"`` takes I = I_y
        (about the horizontal axis).

    Returns
    -------
    BeamSection
        With I_p = I_y + I_z, the polar moment about the centroid, for the
        torsional inertia (the shear centre is taken at the centroid), and
        ``source`` naming the file; each value's own source is in the file.

    References
    ----------
    See the header and the ``source`` of each value in ``data/rails/<name>.toml``.
    """
    _p.choice("bending", bending, BENDINGS)
    known = rail_names()
    if name not in known:
        raise _p.ParameterError("name", name, f"a rail with a file in {_p.data_path('rails')}: one of "
                                              f"{', '.join(known)}")
    values, _ = _p.read_sourced_toml(_p.data_path("rails", name, error=RailFileError), _RAIL_SCHEMA,
                                     error=RailFileError)
    I = values["I_lateral"] if bending == "lateral" else values["I_vertical"]
    return BeamSection(E=values["E"], G=values["G"], A=values["A"], I=I, J=values["J"], rho=values["rho"],
                       I_p=values["I_lateral"] + values["I_vertical"],
                       source=f"data/rails/{name}.toml ({bending} bending)")
