"""fruitarm — the executable companion to Zhang (2014), *Kinematics and Dynamics of Fruit Picking
Robotic Manipulator*: D-H robots, kinematics, trajectories, recursive Newton-Euler dynamics, the
thesis's Puma 560 and the Fruit Picking Arm Designer, in numpy.
"""
from .dh import Robot, dh_robot, inertia_tensor  # noqa: F401
from .models import QREADY, QZERO, puma560  # noqa: F401
from .ikine import IKError, ikine, ikine_all  # noqa: F401
from .trajectory import ctraj, jtraj, lspb, matlab_range, transl  # noqa: F401

__version__ = "0.1.0"
