"""Grasp quality of a set of contacts, without a simulator: the Rust library ``synergrasp-quality``.

The same code computes ``synergrasp quality --input FILE.json`` and the environment's
``info["epsilon"]``; its maths (the wrench space, the search, the exact cones) is documented
at the root of that crate (``cargo doc -p synergrasp-quality --open``).

A contact set is three arrays: ``positions`` (n, 3), the contact points (m); ``normals``
(n, 3), the inward normals, the direction in which the hand pushes on the object (normalised
here, so any non-zero length); ``forces`` (n,), the normal forces (N), ``>= 0``; a contact with
force 0 is left out. ``center`` (3,) is the point torques are taken about (the object's centre
of mass, in the frame of ``positions``). The parameters are named as in the JSON problem of
``synergrasp quality``:

- ``friction``: Coulomb friction coefficient mu, in ``[0, 100]``.
- ``cone_edges``: edges m of each linearised friction cone, ``>= 3``.
- ``torque_scale``: lambda > 0 (1/m), the factor on torques; the environment uses 1 / the object's
  largest distance from ``center`` to its surface, which makes epsilon independent of its size.

Contact i's cone edges are ``d_ij = n_i + mu (cos(2 pi j / m) t1_i + sin(2 pi j / m) t2_i)``
(normal component 1) and its wrench points ``(f_i d_ij, lambda (p_i - c) x f_i d_ij)``; epsilon
is the distance from the origin to the nearest facet of their convex hull W when the origin is
strictly inside W, else 0.

Every function accepts array-likes (converted to float64 arrays) and raises
:class:`synergrasp.errors.InvalidValueError`, a :class:`ValueError`, naming the array, the index
and what is wrong (``forces[2]: must be a finite number >= 0, got -1.0``) for a wrong shape, a
NaN or infinity, a negative force, a zero normal or a parameter out of range. The computation
releases the GIL.

Example::

    import numpy as np
    from synergrasp import quality

    d = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0.2], [0, -1, -0.2]], dtype=float)
    q = quality.evaluate(0.04 * d, -d, [2.0, 2.0, 2.0, 2.0], [0, 0, 0], torque_scale=1 / 0.04)
    q["force_closure"], q["epsilon"]
"""

from __future__ import annotations

from typing import TypedDict

import numpy as np
import numpy.typing as npt

from . import _native

__all__ = [
    "DEFAULT_CONE_EDGES",
    "DEFAULT_FRICTION",
    "DEFAULT_TORQUE_SCALE",
    "GraspQuality",
    "SimoxObject",
    "SimoxQuality",
    "epsilon",
    "epsilon_cone",
    "epsilon_relative",
    "epsilon_unit",
    "evaluate",
    "force_closure",
]

ArrayLike = npt.ArrayLike

_DEFAULTS = _native.quality_defaults()
#: Default Coulomb friction coefficient (that of the Rust ``QualityParams``).
DEFAULT_FRICTION: float = _DEFAULTS["friction"]
#: Default number of edges of each linearised cone.
DEFAULT_CONE_EDGES: int = _DEFAULTS["cone_edges"]
#: Default torque scale (1/m).
DEFAULT_TORQUE_SCALE: float = _DEFAULTS["torque_scale"]


class GraspQuality(TypedDict):
    """All figures of a contact set, as ``synergrasp quality`` prints them."""

    epsilon: float
    epsilon_unit: float
    epsilon_cone: float
    force_closure: bool


def _f64(a: ArrayLike) -> npt.NDArray[np.float64]:
    return np.asarray(a, dtype=np.float64)


def _args(positions: ArrayLike, normals: ArrayLike, forces: ArrayLike, center: ArrayLike) -> tuple:
    return _f64(positions), _f64(normals), _f64(forces), _f64(center)


def epsilon(
    positions: ArrayLike,
    normals: ArrayLike,
    forces: ArrayLike,
    center: ArrayLike,
    *,
    friction: float = DEFAULT_FRICTION,
    cone_edges: int = DEFAULT_CONE_EDGES,
    torque_scale: float = DEFAULT_TORQUE_SCALE,
) -> float:
    """Ferrari-Canny epsilon of the contacts with their forces (linearised friction cones).

    Args:
        positions: contact points, shape (n, 3) (m).
        normals: inward contact normals, shape (n, 3), not zero (normalised here).
        forces: normal forces, shape (n,), finite and ``>= 0`` (N); 0 leaves a contact out.
        center: the point torques are taken about, shape (3,) (m).
        friction: Coulomb friction coefficient mu in ``[0, 100]``.
        cone_edges: edges of each linearised friction cone, ``>= 3``.
        torque_scale: factor lambda > 0 on torques (1/m).

    Returns:
        The distance from the origin to the boundary of the convex hull of the wrench points
        when the origin is strictly inside it, else 0.0 (also when the hull is not
        full-dimensional, e.g. fewer than two contacts). In newtons, since the forces are.

    Raises:
        synergrasp.errors.InvalidValueError: (a ValueError) a wrong shape, a NaN or infinity, a
            negative force, a zero normal, a contact farther than 1e150 from ``center`` or a
            parameter out of range; the message names the array and the index.
    """
    return _native.quality_epsilon(*_args(positions, normals, forces, center), friction, cone_edges, torque_scale)


def epsilon_unit(
    positions: ArrayLike,
    normals: ArrayLike,
    forces: ArrayLike,
    center: ArrayLike,
    *,
    friction: float = DEFAULT_FRICTION,
    cone_edges: int = DEFAULT_CONE_EDGES,
    torque_scale: float = DEFAULT_TORQUE_SCALE,
) -> float:
    """:func:`epsilon` with every positive force set to 1: the quality of where the contacts are.

    Args:
        positions: contact points, shape (n, 3) (m).
        normals: inward contact normals, shape (n, 3), not zero (normalised here).
        forces: normal forces, shape (n,), finite and ``>= 0``: only whether each is > 0 counts.
        center: the point torques are taken about, shape (3,) (m).
        friction: Coulomb friction coefficient mu in ``[0, 100]``.
        cone_edges: edges of each linearised friction cone, ``>= 3``.
        torque_scale: factor lambda > 0 on torques (1/m).

    Returns:
        The epsilon of unit forces at the contacts whose force is positive (dimensionless).

    Raises:
        synergrasp.errors.InvalidValueError: (a ValueError) a wrong shape, a NaN or infinity, a
            negative force, a zero normal, a contact farther than 1e150 from ``center`` or a
            parameter out of range; the message names the array and the index.
    """
    return _native.quality_epsilon_unit(*_args(positions, normals, forces, center), friction, cone_edges, torque_scale)


def epsilon_relative(
    positions: ArrayLike,
    normals: ArrayLike,
    forces: ArrayLike,
    center: ArrayLike,
    *,
    friction: float = DEFAULT_FRICTION,
    cone_edges: int = DEFAULT_CONE_EDGES,
    torque_scale: float = DEFAULT_TORQUE_SCALE,
) -> float:
    """:func:`epsilon` divided by the largest force: the quality of the environment's reward v1.

    The epsilon of the contacts once their forces are scaled so that the most loaded carries 1:
    scaling every force by one factor leaves it unchanged (epsilon is homogeneous of degree 1
    in the forces); at most :func:`epsilon_unit`, equal to it when all forces are equal. The
    Rust ``QualitySolver::epsilon_relative``, with the same arithmetic.

    Args:
        positions, normals, forces, center, friction, cone_edges, torque_scale: as for
            :func:`epsilon`.

    Returns:
        ``epsilon / max(forces)`` (dimensionless), 0.0 when either is 0.

    Raises:
        synergrasp.errors.InvalidValueError: as :func:`epsilon`.
    """
    e = epsilon(positions, normals, forces, center, friction=friction, cone_edges=cone_edges, torque_scale=torque_scale)
    f = _f64(forces)
    peak = float(f.max()) if f.size else 0.0
    return e / peak if e > 0.0 and peak > 0.0 else 0.0


def epsilon_cone(
    positions: ArrayLike,
    normals: ArrayLike,
    forces: ArrayLike,
    center: ArrayLike,
    *,
    friction: float = DEFAULT_FRICTION,
    cone_edges: int = DEFAULT_CONE_EDGES,
    torque_scale: float = DEFAULT_TORQUE_SCALE,
) -> float:
    """:func:`epsilon` of the exact Coulomb cones ``{f_i (n_i + mu t) : |t| = 1, t . n_i = 0}``.

    No linearisation: the value is at least :func:`epsilon`'s. ``cone_edges`` only sets the
    points the search starts from.

    Args:
        positions: contact points, shape (n, 3) (m).
        normals: inward contact normals, shape (n, 3), not zero (normalised here).
        forces: normal forces, shape (n,), finite and ``>= 0`` (N); 0 leaves a contact out.
        center: the point torques are taken about, shape (3,) (m).
        friction: Coulomb friction coefficient mu in ``[0, 100]``.
        cone_edges: edges of each linearised friction cone, ``>= 3``.
        torque_scale: factor lambda > 0 on torques (1/m).

    Returns:
        The distance within a certified relative 1e-8 (from above), or 0.0 when the origin is
        not strictly inside. On badly conditioned problems (torque arms far beyond the object,
        forces over several decades) the search may stop at its budget of 4,096 vertices or
        2^19 facets first and return its best upper bound.

    Raises:
        synergrasp.errors.InvalidValueError: (a ValueError) a wrong shape, a NaN or infinity, a
            negative force, a zero normal, a contact farther than 1e150 from ``center`` or a
            parameter out of range; the message names the array and the index.
    """
    return _native.quality_epsilon_cone(*_args(positions, normals, forces, center), friction, cone_edges, torque_scale)


def force_closure(
    positions: ArrayLike,
    normals: ArrayLike,
    forces: ArrayLike,
    center: ArrayLike,
    *,
    friction: float = DEFAULT_FRICTION,
    cone_edges: int = DEFAULT_CONE_EDGES,
    torque_scale: float = DEFAULT_TORQUE_SCALE,
) -> bool:
    """Whether the contacts with positive force can resist any wrench: ``epsilon_unit(...) > 0``.

    Args:
        positions: contact points, shape (n, 3) (m).
        normals: inward contact normals, shape (n, 3), not zero (normalised here).
        forces: normal forces, shape (n,), finite and ``>= 0`` (N); 0 leaves a contact out.
        center: the point torques are taken about, shape (3,) (m).
        friction: Coulomb friction coefficient mu in ``[0, 100]``.
        cone_edges: edges of each linearised friction cone, ``>= 3``.
        torque_scale: factor lambda > 0 on torques (1/m).

    Returns:
        True when the origin is strictly inside the hull of the unit-force wrench points.

    Raises:
        synergrasp.errors.InvalidValueError: (a ValueError) a wrong shape, a NaN or infinity, a
            negative force, a zero normal, a contact farther than 1e150 from ``center`` or a
            parameter out of range; the message names the array and the index.
    """
    return _native.quality_force_closure(*_args(positions, normals, forces, center), friction, cone_edges, torque_scale)


def evaluate(
    positions: ArrayLike,
    normals: ArrayLike,
    forces: ArrayLike,
    center: ArrayLike,
    *,
    friction: float = DEFAULT_FRICTION,
    cone_edges: int = DEFAULT_CONE_EDGES,
    torque_scale: float = DEFAULT_TORQUE_SCALE,
) -> GraspQuality:
    """All four figures at once, as ``synergrasp quality`` computes and prints them.

    Args:
        positions: contact points, shape (n, 3) (m).
        normals: inward contact normals, shape (n, 3), not zero (normalised here).
        forces: normal forces, shape (n,), finite and ``>= 0`` (N); 0 leaves a contact out.
        center: the point torques are taken about, shape (3,) (m).
        friction: Coulomb friction coefficient mu in ``[0, 100]``.
        cone_edges: edges of each linearised friction cone, ``>= 3``.
        torque_scale: factor lambda > 0 on torques (1/m).

    Returns:
        ``{"epsilon", "epsilon_unit", "epsilon_cone", "force_closure"}``, each as its function
        returns it (bit for bit).

    Raises:
        synergrasp.errors.InvalidValueError: (a ValueError) a wrong shape, a NaN or infinity, a
            negative force, a zero normal, a contact farther than 1e150 from ``center`` or a
            parameter out of range; the message names the array and the index.
    """
    e, u, c, fc = _native.quality_evaluate(*_args(positions, normals, forces, center), friction, cone_edges, torque_scale)
    return {"epsilon": e, "epsilon_unit": u, "epsilon_cone": c, "force_closure": fc}


class SimoxQuality(TypedDict):
    """Simox's figures of a contact set (:meth:`SimoxObject.quality`)."""

    #: Simox's epsilon: ``gws`` / the object wrench space's value (``gws`` when that is 0).
    epsilon: float
    #: Distance from the vertex centroid of the grasp wrench space's hull to its nearest facet.
    gws: float
    #: Distance from the origin to that hull's boundary, 0 unless in force closure.
    classic: float
    #: The origin strictly inside that hull (Simox's ``isGraspForceClosure``).
    force_closure: bool


class SimoxObject:
    """An object as Simox's GraspStudio sees it, for its epsilon (the simulator of the paper).

    The differences from :func:`epsilon`, all Simox's: 45 degree cones whatever the friction
    (``quirk=True``), unit cone edges (a positive force only switches a contact on), torques
    about the mean of the mesh vertices scaled by 2 / the largest side of its bounding box, the
    distance measured from the hull's vertex centroid, normalised by the same value of an
    object wrench space built from surface samples. The Rust docs of
    ``synergrasp_quality::simox`` list them one by one.

    Args:
        vertices: the object's mesh vertices, shape (k, 3) (m), in the frame of the contacts.
        sample_points: points on its surface for the object wrench space, shape (s, 3), e.g. its
            triangles' centroids.
        sample_normals: their outward normals, shape (s, 3), not zero.
        friction: friction coefficient (Simox's default 0.35); used for the cones only when
            ``quirk`` is False (half-angle atan(friction)).
        cone_edges: edges per cone, ``>= 3``.
        quirk: Simox's 45 degree cones.

    Raises:
        synergrasp.errors.InvalidValueError: (a ValueError) a wrong shape, a NaN or infinity, a
            zero normal, vertices without extent or a parameter out of range.
    """

    def __init__(
        self,
        vertices: ArrayLike,
        sample_points: ArrayLike,
        sample_normals: ArrayLike,
        *,
        friction: float = _DEFAULTS["simox_friction"],
        cone_edges: int = _DEFAULTS["simox_cone_edges"],
        quirk: bool = _DEFAULTS["simox_quirk"],
    ) -> None:
        self._inner = _native.SimoxObject(_f64(vertices), _f64(sample_points), _f64(sample_normals), friction, cone_edges, bool(quirk))

    @property
    def center(self) -> tuple[float, float, float]:
        """The mean of the mesh vertices (m): the point torques are taken about."""
        return tuple(self._inner.center)  # type: ignore[return-value]

    @property
    def torque_factor(self) -> float:
        """2 / the largest side of the mesh's bounding box (1/m)."""
        return self._inner.torque_factor

    @property
    def ows(self) -> float:
        """The object wrench space's value, the denominator of Simox's epsilon."""
        return self._inner.ows

    def quality(self, positions: ArrayLike, normals: ArrayLike, forces: ArrayLike) -> SimoxQuality:
        """Simox's figures of a contact set on this object.

        Args:
            positions: contact points, shape (n, 3) (m), in the frame of the vertices.
            normals: inward contact normals, shape (n, 3), not zero.
            forces: normal forces, shape (n,), ``>= 0``: a positive force switches a contact on
                whatever its size; a zero one adds a point at the origin, as Simox does.

        Returns:
            ``{"epsilon", "gws", "classic", "force_closure"}`` (see :class:`SimoxQuality`).

        Raises:
            synergrasp.errors.InvalidValueError: as :func:`epsilon`.
        """
        e, g, c, fc = self._inner.quality(_f64(positions), _f64(normals), _f64(forces))
        return {"epsilon": e, "gws": g, "classic": c, "force_closure": fc}
