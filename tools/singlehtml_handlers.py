"""Sphinx extension of the PDF build (tools/build_pdf.py): the ``singlehtml`` builder gets every
node visitor registered for ``html``.

Sphinx looks a builder's node visitors up by its name first and by its format only when no
extension registered one for that name; an extension of the book registers a ``singlehtml``
visitor, so myst-nb's (``HideCodeCellNode``, the collapsed code cells) and the others registered
for ``html`` were missing there and the build failed.
"""

from __future__ import annotations


def _merge(app, config=None) -> None:
    handlers = app.registry.translation_handlers
    single = handlers.setdefault("singlehtml", {})
    for node, visitors in handlers.get("html", {}).items():
        single.setdefault(node, visitors)


def setup(app):
    app.connect("config-inited", _merge, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
