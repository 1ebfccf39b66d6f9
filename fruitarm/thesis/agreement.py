"""The library checked against independent references, as numbers for the book's validation
appendix.

- :func:`pinocchio_agreement` — largest absolute difference between our kinematics and dynamics
  and Pinocchio's at random states (forward kinematics, rne with and without motor inertia,
  gravity load, inertia matrix, forward dynamics, Jacobian);
- :func:`pinocchio_timing` — wall time of our batch functions against a Python loop over the
  same Pinocchio algorithm, measured in one run (for display only: nothing asserts a timing);
- :func:`symbolic_agreement` — the generated closed form of Armstrong's model
  (:mod:`fruitarm.symbolic.generated.puma560`) against the numeric rne.

Pinocchio models neither joint friction nor the Toolbox's friction conventions, so the dynamics
comparisons use ``robot.nofriction("all")`` (motor inertia ``Jm G^2`` kept as Pinocchio's
armature) or ``robot.nomotor()`` (rigid links only).
"""

from __future__ import annotations

import time

import numpy as np

from ..models import puma560
from ..pinocchio import fkine_pin, load_pinocchio, pin_batch, to_pinocchio
from ..symbolic.generated import puma560 as gen

__all__ = [
    "closed_form_timing",
    "pinocchio_agreement",
    "pinocchio_timing",
    "QUANTITIES",
    "random_states",
    "symbolic_agreement",
]

#: The quantities :func:`pinocchio_agreement` compares, in display order, with their units.
QUANTITIES = {
    "fkine": "m (pose entries)",
    "rne, rigid links": "N m",
    "rne, with motor inertia": "N m",
    "gravload": "N m",
    "inertia": "kg m^2",
    "accel": "rad/s^2",
    "jacob0": "m/rad, 1",
}


def _rng(rng):
    return rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)


def random_states(n: int, N: int, rng=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``N`` random states of an ``n``-joint robot: q uniform in [-pi, pi] rad, qd ~ N(0, 2) rad/s,
    qdd ~ N(0, 5) rad/s^2, each (N, n). rng: a Generator or a seed."""
    if int(N) != N or N < 1:
        raise ValueError(f"N must be a positive number of states, got {N!r}")
    g = _rng(rng)
    N = int(N)
    return g.uniform(-np.pi, np.pi, (N, n)), g.normal(0, 2, (N, n)), g.normal(0, 5, (N, n))


def _pin_inertia(pin, model, q):
    M = pin_batch(pin.crba, model, q)
    return np.triu(M) + np.triu(M, 1).transpose(0, 2, 1)  # crba fills the upper triangle


def _pin_jacobians(pin, model, q):
    data = model.createData()
    fid = model.getFrameId("tool")
    return np.array(
        [
            pin.computeFrameJacobian(model, data, qi, fid, pin.LOCAL_WORLD_ALIGNED).copy()
            for qi in q
        ]
    )


def pinocchio_agreement(robot, N: int = 1000, rng=None, reference=None) -> dict[str, float]:
    """Max |ours - Pinocchio| over ``N`` random states for each of :data:`QUANTITIES`.

    robot: the :class:`~fruitarm.dh.Robot` whose functions are checked; reference: the robot
    Pinocchio's model is built from (default ``robot``; another one shows that the comparison
    can fail). rng: a Generator or a seed.
    """
    pin = load_pinocchio()
    ref = robot if reference is None else reference
    if ref.n != robot.n:
        raise ValueError(f"reference must have {robot.n} joints like robot, got {ref.n}")
    model, rigid = to_pinocchio(ref), to_pinocchio(ref, armature=False)
    q, qd, qdd = random_states(robot.n, N, rng)
    drive = robot.nofriction("all")
    out = {
        "fkine": robot.fkine(q) - fkine_pin(model, q),
        "rne, rigid links": robot.nomotor().rne(q, qd, qdd)
        - pin_batch(pin.rnea, rigid, q, qd, qdd),
        "rne, with motor inertia": drive.rne(q, qd, qdd) - pin_batch(pin.rnea, model, q, qd, qdd),
        "gravload": robot.gravload(q) - pin_batch(pin.computeGeneralizedGravity, model, q),
        "inertia": robot.inertia(q) - _pin_inertia(pin, model, q),
        "accel": drive.accel(q, qd, qdd) - pin_batch(pin.aba, model, q, qd, qdd),
        "jacob0": robot.jacob0(q) - _pin_jacobians(pin, model, q),
    }
    return {k: float(np.abs(v).max()) for k, v in out.items()}


def _best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def pinocchio_timing(
    robot, N: int = 1000, rng=None, repeat: int = 3
) -> dict[str, tuple[float, float]]:
    """``{name: (ours s, Pinocchio s)}``: best of ``repeat`` wall times for ``N`` samples, our
    vectorised call against a Python loop over Pinocchio's algorithm (fkine, rne, gravload,
    inertia, accel). Machine- and load-dependent: for display, never for assertions."""
    if int(repeat) != repeat or repeat < 1:
        raise ValueError(f"repeat must be a positive number of runs, got {repeat!r}")
    pin = load_pinocchio()
    model = to_pinocchio(robot)
    q, qd, qdd = random_states(robot.n, N, rng)
    drive = robot.nofriction("all")
    pairs = {
        "fkine": (lambda: robot.fkine(q), lambda: fkine_pin(model, q)),
        "rne": (lambda: drive.rne(q, qd, qdd), lambda: pin_batch(pin.rnea, model, q, qd, qdd)),
        "gravload": (
            lambda: robot.gravload(q),
            lambda: pin_batch(pin.computeGeneralizedGravity, model, q),
        ),
        "inertia": (lambda: robot.inertia(q), lambda: pin_batch(pin.crba, model, q)),
        "accel": (lambda: drive.accel(q, qd, qdd), lambda: pin_batch(pin.aba, model, q, qd, qdd)),
    }
    return {k: (_best(ours, repeat), _best(theirs, repeat)) for k, (ours, theirs) in pairs.items()}


def symbolic_agreement(N: int = 1000, rng=None, robot=None) -> dict[str, float]:
    """Max |generated closed form - numeric| over ``N`` random states: ``tau`` against
    ``rne``, ``A`` against ``inertia``, ``G`` against ``gravload`` (rigid links, the generated
    module's model). robot: the numeric model compared (default ``puma560()``, the one the module
    was generated from)."""
    rigid = (puma560() if robot is None else robot).nomotor()
    if rigid.n != gen.N_JOINTS:
        raise ValueError(
            f"robot must have {gen.N_JOINTS} joints like the generated module, got {rigid.n}"
        )
    q, qd, qdd = random_states(rigid.n, N, rng)
    return {
        "tau": float(np.abs(gen.tau(q, qd, qdd) - rigid.rne(q, qd, qdd)).max()),
        "A": float(np.abs(gen.A(q) - rigid.inertia(q)).max()),
        "G": float(np.abs(gen.G(q) - rigid.gravload(q)).max()),
    }


def closed_form_timing(N: int = 1000, rng=None, repeat: int = 3) -> dict[str, tuple[float, float]]:
    """``{"tau": (generated s, rne s), "A": (generated s, inertia s)}`` for ``N`` states of the
    thesis's Puma 560 (rigid links): best of ``repeat`` wall times. For display only."""
    rigid = puma560().nomotor()
    q, qd, qdd = random_states(rigid.n, N, rng)
    return {
        "tau": (
            _best(lambda: gen.tau(q, qd, qdd), repeat),
            _best(lambda: rigid.rne(q, qd, qdd), repeat),
        ),
        "A": (_best(lambda: gen.A(q), repeat), _best(lambda: rigid.inertia(q), repeat)),
    }
