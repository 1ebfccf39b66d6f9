"""The Puma 560 of the thesis (chapters 3 and 4), and the consensus parameter set it cites.

Everything is read from ``data/puma560/``: D-H (Table 3-1), joint limits (chapter-3 listing), link
inertials (Tables 4-1 ... 4-3 as typed in the chapter-4 listing) and motor data (chapter 4).
"""

from __future__ import annotations

import functools

import numpy as np

from ..dh import Robot, inertia_tensor
from ..io import DataError, data_path, read_table
from ..lazy import lazy_constants as _lazy_constants
from .results import thesis_vector

__all__ = ["PARAMS", "puma560", "QREADY", "qready", "QZERO"]

PARAMS = ("thesis", "thesis-text", "consensus")

_DH_UNITS = {"alpha": "rad", "a": "m", "d": "m", "offset": "rad"}
_LINK_UNITS = {
    "m": "kg",
    "rx": "m",
    "ry": "m",
    "rz": "m",
    **{k: "kg*m^2" for k in ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz")},
}
_MOTOR_UNITS = {"Jm": "kg*m^2", "G": "1", "B": "N*m*s/rad", "Tc_pos": "N*m", "Tc_neg": "N*m"}

#: The zero pose.
QZERO = np.zeros(6)
QZERO.setflags(write=False)


@functools.cache
def qready() -> np.ndarray:
    """The thesis's ready pose ``qready = [0 -pi/4 pi/4 0 0 0]`` (6,) rad, read-only, read from
    ``data/thesis/results.csv`` on first use (nothing is read at import time). ``QREADY`` is the
    same array as a module attribute.

    >>> qready().round(4)
    array([ 0.    , -0.7854,  0.7854,  0.    ,  0.    ,  0.    ])
    """
    q = thesis_vector("ch3.qready")
    q.setflags(write=False)
    return q


__getattr__ = _lazy_constants(__name__, QREADY=qready)  # read from data/ on first access


def _links(folder: tuple[str, ...], text: bool):
    lk = read_table(data_path(*folder, "links.csv"), _LINK_UNITS)
    if text:
        diff = read_table(data_path("puma560", "text_vs_code.csv"))
        for link, col, val in zip(diff["link"], diff["column"], diff["text"]):
            name = col.split("[")[0]
            lk[name] = lk[name].copy()
            lk[name][int(link) - 1] = float(val)
    com = np.column_stack([lk["rx"], lk["ry"], lk["rz"]])
    six = np.column_stack([lk[k] for k in ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz")])
    return lk["m"], com, np.array([inertia_tensor(v) for v in six])


def puma560(params: str = "thesis", friction_model: str = "rtb8") -> Robot:
    """The Puma 560 as a :class:`~fruitarm.dh.Robot`.

    params:
        ``"thesis"`` — the thesis's model as its listings built it (Paul's inertials; where Table
        4-3
        prints Iyy4 = 2.53e-3 the listing has 2.5e-3, and Table 4-2 prints z6 = 0.0 where the
        listing has 0.01: the listing's values are used, since they produced the thesis's figures);
        ``"thesis-text"`` — the same with the tables' values; ``"consensus"`` — Corke &
        Armstrong-Helouvry (1994) inertials, with their own D-H frames (offset 0.15005 on link 3).
    friction_model:
        ``"rtb8"`` (default) — joint friction as the Toolbox releases 7-8 of the thesis computed
        it,
        ``G * (B qd + Tc)``; ``"rtb9"`` — as Toolbox 9 and later, ``|G| (|G| B qd + Tc)``.
        See :func:`fruitarm.dynamics.friction`.

    >>> r = puma560()
    >>> r.n, r.qlim[:3].round(4).tolist()[0], float(r.link_inertia[3, 1, 1])
    (6, [-2.7925, 2.7925], 0.0025)
    """
    if params not in PARAMS:
        raise ValueError(f"params must be one of {PARAMS}, got {params!r}")
    folder = ("puma560", "consensus") if params == "consensus" else ("puma560",)
    dh = read_table(data_path(*folder, "dh.csv"), _DH_UNITS)
    n = dh["alpha"].size
    if n != 6:
        raise DataError(f"{data_path(*folder, 'dh.csv')}: expected 6 links, found {n}")
    lim = read_table(data_path("puma560", "joint_limits.csv"), {"qmin": "rad", "qmax": "rad"})
    qlim = np.tile([-np.inf, np.inf], (n, 1))
    for link, lo, hi in zip(lim["link"], lim["qmin"], lim["qmax"]):
        qlim[int(link) - 1] = (lo, hi)
    mass, com, inertia = _links(folder, text=params == "thesis-text")
    mot = read_table(data_path("puma560", "motors.csv"), _MOTOR_UNITS)
    return Robot(
        alpha=dh["alpha"],
        a=dh["a"],
        d=dh["d"],
        offset=dh["offset"],
        theta=np.zeros(n),
        prismatic=np.array([j.strip() == "P" for j in dh["joint"]], dtype=bool),
        qlim=qlim,
        mass=mass,
        com=com,
        link_inertia=inertia,
        Jm=mot["Jm"],
        G=mot["G"],
        B=mot["B"],
        Tc=np.column_stack([mot["Tc_pos"], mot["Tc_neg"]]),
        name=f"Puma 560 ({params})",
        friction_model=friction_model,
    )
