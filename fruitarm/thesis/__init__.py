"""The reproduction of the thesis, in one place: the numbers it reports (:mod:`.params`), the
chapter-3 and chapter-4 Toolbox pipelines (:mod:`.ch3`, :mod:`.ch4`), Tables 5-1 and 5-2
regenerated (:mod:`.ch5`), the rows of the reproduction report (:mod:`.report_rows`) and the
agreement with independent references (:mod:`.agreement`, Pinocchio and the closed form).

The listings' shared setting (time vector, pause, ready pose) lives with the models, since the
designer uses it too: :func:`fruitarm.models.thesis_time`, :func:`~fruitarm.models.thesis_pause`,
:func:`~fruitarm.models.qready`; they are re-exported here.
"""

from ..models import qready, thesis_pause, thesis_time
from .ch3 import (
    FKExample,
    IKExample,
    fit_degree,
    fk_example,
    ik_example,
    matching_branch,
    reach_pause_return,
    reach_pose,
)
from .ch4 import IDExample, gravity_share, id_example, max_torque_vs_duration
from .params import Reported, reported

__all__ = [
    "fit_degree",
    "fk_example",
    "FKExample",
    "gravity_share",
    "id_example",
    "IDExample",
    "ik_example",
    "IKExample",
    "matching_branch",
    "max_torque_vs_duration",
    "qready",
    "reach_pause_return",
    "reach_pose",
    "Reported",
    "reported",
    "thesis_pause",
    "thesis_time",
]
