"""The app layer: the command line, the designer GUI and the served Fruit Picking Arm Designer
(:mod:`.designer_app`, ``python -m fruitarm app``), the only layer that imports both computing
and drawing."""
