"""fruitarm — the executable companion to Zhang (2014), *Kinematics and Dynamics of Fruit Picking
Robotic Manipulator*: D-H robots, kinematics, trajectories, recursive Newton-Euler dynamics, the
thesis's Puma 560 and the Fruit Picking Arm Designer, in numpy.

Importing the package reads no file: ``QREADY`` is read from the package's data on first access.
"""

from .dh import Robot, dh_robot, inertia_tensor
from .ik import IKError, ikine, ikine_all
from .lazy import lazy_constants as _lazy_constants
from .models import QZERO, puma560, qready
from .trajectory import ctraj, jtraj, lspb, matlab_range, transl

__all__ = [
    "ctraj",
    "dh_robot",
    "IKError",
    "ikine",
    "ikine_all",
    "inertia_tensor",
    "jtraj",
    "lspb",
    "matlab_range",
    "puma560",
    "QREADY",
    "qready",
    "QZERO",
    "Robot",
    "transl",
]

__version__ = "0.1.0"


__getattr__ = _lazy_constants(__name__, QREADY=qready)  # read from data/ on first access
