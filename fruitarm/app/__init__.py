"""The application layer: the command line (:mod:`.cli`, ``python -m fruitarm``), the designer
GUI (:mod:`.gui`), the served Fruit Picking Arm Designer (:mod:`.designer_app`,
``python -m fruitarm app``) and the designer's HTML report writer (:mod:`.html_report`) — the
only layer that imports both the computing packages and the drawing one."""

__all__: list[str] = []  # submodules only, imported on use
