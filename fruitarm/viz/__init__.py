"""Drawing the thesis's results: matplotlib figures (:mod:`.figures`, styled by :mod:`.style`),
tables (:mod:`.tables`), stick-figure geometry (:mod:`.skeleton`) and meshcat 3-D scenes and
animations (:mod:`.meshcat`). Submodules are imported on use; importing this package is cheap.
"""

__all__: list[str] = []  # submodules only, imported on use
