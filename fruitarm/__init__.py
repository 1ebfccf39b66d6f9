"""fruitarm — the executable companion to Zhang (2014), *Kinematics and Dynamics of Fruit Picking
Robotic Manipulator*: D-H robots, kinematics, trajectories, recursive Newton-Euler dynamics, the
thesis's Puma 560 and the Fruit Picking Arm Designer, in numpy.

Importing the package reads no file: ``QREADY`` is read from the package's data on first access.
"""
from .dh import Robot, dh_robot, inertia_tensor  # noqa: F401
from .ikine import IKError, ikine, ikine_all  # noqa: F401
from .models import QZERO, puma560, qready  # noqa: F401
from .trajectory import ctraj, jtraj, lspb, matlab_range, transl  # noqa: F401

__version__ = "0.1.0"


def __getattr__(name: str):
    if name == "QREADY":            # a lazy constant: read from data/ on first access
        return qready()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
