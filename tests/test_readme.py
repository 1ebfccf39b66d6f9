"""The README's example runs and prints what its comments promise."""

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def test_readme_leads_with_the_two_commands():
    text = README.read_text()
    first_block = text.split("```")[1]
    assert "make book" in first_block and "make test" in first_block


def test_readme_example_runs_and_reproduces_fk_example():
    code = re.search(r"```python\n(.*?)```", README.read_text(), re.S).group(1)
    assert len(code.strip().splitlines()) <= 12
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(README), "exec"), {})  # our own README, not user input
    lines = out.getvalue().splitlines()
    assert lines[0] == "[0.5 0.6 0.3]"
    assert len(lines) == 2
