"""The application layer: the command line (:mod:`.cli`, ``python -m fruitarm``), the designer
GUI (:mod:`.gui`) and the designer's HTML report writer (:mod:`.html_report`) — the only layer
that imports both the computing packages and the drawing one."""
