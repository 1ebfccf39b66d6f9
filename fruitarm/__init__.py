"""fruitarm — the executable companion to Zhang (2014), *Kinematics and Dynamics of Fruit Picking
Robotic Manipulator*: D-H robots, kinematics, trajectories, recursive Newton-Euler dynamics, the
thesis's Puma 560 and the Fruit Picking Arm Designer, in numpy.

Importing the package reads no file: ``QREADY`` is read from the package's data on first access.
"""

from .dh import Robot, dh_robot, inertia_tensor  # noqa: F401
from .ikine import IKError, ikine, ikine_all  # noqa: F401
from .lazy import lazy_constants
from .models import QZERO, puma560, qready  # noqa: F401
from .trajectory import ctraj, jtraj, lspb, matlab_range, transl  # noqa: F401

__version__ = "0.1.0"


__getattr__ = lazy_constants(__name__, QREADY=qready)  # read from data/ on first access
