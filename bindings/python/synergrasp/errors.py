"""The exceptions of synergrasp: one class per variant of the Rust ``EnvError``.

Every error raised by the environment for a reason of its own is a :class:`SynergraspError`;
the ones caused by a bad argument are also :class:`ValueError`, so ``except ValueError`` keeps
working for code that does not know synergrasp. The native module raises them through one
conversion function (``to_py_err`` in bindings/src/lib.rs), with the Rust error's message, which
names the field, what is wrong and the valid choices.

==============================  ===========================  ==========================================
exception                       also a                       raised for
==============================  ===========================  ==========================================
:class:`UnknownObjectError`     ValueError                   an object name not in the object set
:class:`UnknownGraspError`      ValueError                   a grasp type not in the taxonomy
:class:`NotAffordedError`       ValueError                   a grasp type the object does not afford
:class:`InvalidValueError`      ValueError                   a configuration value out of range, of the
                                                             wrong type, or a bad seed list; an input
                                                             of :mod:`synergrasp.quality` of the wrong
                                                             shape or out of range
:class:`InvalidActionError`     ValueError                   an action of the wrong shape, or with NaN
                                                             or infinity
:class:`NeedsResetError`        gymnasium.error.ResetNeeded  ``step`` before the first ``reset``, or
                                                             after the episode ended
:class:`ModelError`             RuntimeError                 a synergy model file missing, corrupt or
                                                             not fitting the others
:class:`CompileError`           RuntimeError                 MuJoCo refusing a scene
:class:`RenderError`            RuntimeError                 no OpenGL backend that renders here, or
                                                             the renderer process failing
==============================  ===========================  ==========================================

An unknown keyword argument to :class:`synergrasp.GraspEnv` (and so to ``gymnasium.make``) is a
plain :class:`TypeError`, as for any Python callable, naming the valid keywords. A Rust panic
(a bug) is pyo3's :class:`PanicException` (importable from here), a ``BaseException``, so
``except Exception`` does not swallow it: Python survives it, and the environment raises
:class:`NeedsResetError` until it is reset.

After any of these errors the environment is unchanged and still works: an invalid action
leaves the episode where it was, so the next valid ``step`` continues it.
"""

from __future__ import annotations

import gymnasium.error

from ._native import PanicException

__all__ = [
    "PanicException",
    "SynergraspError",
    "UnknownObjectError",
    "UnknownGraspError",
    "NotAffordedError",
    "CompileError",
    "InvalidValueError",
    "ModelError",
    "InvalidActionError",
    "NeedsResetError",
    "RenderError",
]


class SynergraspError(Exception):
    """Base class of every error of the synergrasp environment."""


class UnknownObjectError(SynergraspError, ValueError):
    """An object name that is not in the object set; the message lists the valid objects."""


class UnknownGraspError(SynergraspError, ValueError):
    """A grasp type name that is not in the taxonomy; the message lists the valid grasp types."""


class NotAffordedError(SynergraspError, ValueError):
    """A grasp type that the object does not afford; the message lists those it affords."""


class CompileError(SynergraspError, RuntimeError):
    """MuJoCo refused to compile a scene (MuJoCo's message included)."""


class InvalidValueError(SynergraspError, ValueError):
    """A configuration value out of its valid range or of the wrong type, or a bad input of
    :mod:`synergrasp.quality`; the message names the field (or array and index) and what is valid."""


class ModelError(SynergraspError, RuntimeError):
    """A synergy model file that is missing, corrupt or does not fit the others (path included)."""


class InvalidActionError(SynergraspError, ValueError):
    """An action of the wrong shape, or with a non-finite value (NaN, +-inf). Finite values
    outside [-1, 1] are not an error: they are clipped."""


class NeedsResetError(SynergraspError, gymnasium.error.ResetNeeded):
    """``step`` called before the first ``reset``, or after the episode ended (terminated or
    truncated): call ``reset``. Also a ``gymnasium.error.ResetNeeded``, the error Gymnasium's
    ``OrderEnforcing`` wrapper raises for the first case."""


class RenderError(SynergraspError, RuntimeError):
    """``render()`` could not draw a frame: no OpenGL backend works on this machine (the message
    names each one tried, why it failed, and what to install or set), or the renderer process
    failed. The environment is unaffected; a later ``render()`` tries again."""
