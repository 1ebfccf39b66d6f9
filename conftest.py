"""pytest set-up shared by tests/ and the doctests in fruitarm/.

Under CI (``CI`` set, as .ci/run's environment has it) hypothesis runs derandomized, so a CI run
is repeatable; locally it keeps exploring new examples.
"""

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI"):
    settings.load_profile("ci")
