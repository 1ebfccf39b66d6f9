"""The same designer GUI inside JupyterLab: ``jupyter lab --ip 127.0.0.1 --no-browser`` with a
token on a free port in a temporary folder, a notebook whose one cell is
``fruitarm.app.designer_app.show()`` (the app served from the kernel, shown in an iframe), run in
headless Chromium (Playwright, tests/browser.py) and driven as in tests/test_app_browser.py: a
typed coordinate gives
``design_arm``'s a, b, d and a new torque plot, an invalid entry its message; no request leaves
127.0.0.1. Skipped if /usr/bin/chromium or JupyterLab (requirements.txt) is missing."""

from __future__ import annotations

import json
import os
import secrets
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from browser import chromium_or_skip, stop, wait_for
from test_app_browser import check_abd, page_fruits, shown, type_into

ROOT = Path(__file__).resolve().parent.parent

pytestmark = [
    pytest.mark.skipif(
        subprocess.run([sys.executable, "-c", "import jupyterlab"]).returncode != 0,
        reason="JupyterLab is not installed (requirements.txt pins it)",
    ),
]

NOTEBOOK = {
    "cells": [
        {
            "cell_type": "code",
            "execution_count": None,
            "id": "app",
            "metadata": {},
            "outputs": [],
            "source": "from fruitarm.app.designer_app import show\nshow()",
        }
    ],
    "metadata": {
        "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"}
    },
    "nbformat": 4,
    "nbformat_minor": 5,
}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("lab")
    (tmp / "designer.ipynb").write_text(json.dumps(NOTEBOOK))
    port, token = free_port(), secrets.token_hex(16)
    env = dict(
        os.environ,
        PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
        JUPYTER_CONFIG_DIR=str(tmp / ".cfg"),
        JUPYTER_RUNTIME_DIR=str(tmp / ".rt"),
        JUPYTERLAB_WORKSPACES_DIR=str(tmp / ".ws"),
        HOME=str(tmp),
    )
    log = open(tmp / "lab.log", "w")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "jupyter",
            "lab",
            "--ip",
            "127.0.0.1",
            "--no-browser",
            f"--port={port}",
            "--ServerApp.port_retries=0",
            f"--IdentityProvider.token={token}",
            f"--ServerApp.root_dir={tmp}",
            "--LabApp.expose_app_in_browser=True",
            "--LabApp.news_url=",
            "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
            "--LabApp.extension_manager=readonly",
            *(["--allow-root"] if os.geteuid() == 0 else []),
        ],
        cwd=tmp,
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 120
        while True:
            try:
                urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=5)
                break
            except OSError:
                assert proc.poll() is None, (tmp / "lab.log").read_text()[-2000:]
                assert time.monotonic() < deadline, "JupyterLab did not start"
                time.sleep(1)
        yield base, token
    finally:
        stop(proc, 20)
        log.close()


def test_the_gui_inside_jupyterlab(lab, page, guard):
    chromium_or_skip()
    base, token = lab
    page.goto(f"{base}/lab/tree/designer.ipynb?token={token}", timeout=120_000)
    page.wait_for_timeout(2000)
    kernel = (
        "(() => { const w = window.jupyterapp && jupyterapp.shell.currentWidget;"
        " const k = w && w.sessionContext && w.sessionContext.session &&"
        " w.sessionContext.session.kernel; return !!k && k.status === 'idle'; })()"
    )
    assert wait_for(page, kernel, timeout=120), "the notebook's kernel did not start"
    page.evaluate("jupyterapp.commands.execute('notebook:run-all-cells').then(() => true)")
    src = wait_for(
        page, "(document.querySelector('.jp-OutputArea iframe') || {}).src", timeout=120
    )
    assert src and src.startswith("http://127.0.0.1:"), src
    deadline = time.monotonic() + 60
    while not any(f.url.startswith(src) for f in page.frames):
        assert time.monotonic() < deadline, f"no app frame: {[f.url for f in page.frames]}"
        page.wait_for_timeout(500)
    app = next(f for f in page.frames if f.url.startswith(src))
    assert wait_for(app, "document.body && document.body.dataset.state === 'ok'", timeout=60)
    torque = app.evaluate("document.getElementById('plot-torques').innerHTML")
    type_into(app, "in-front-x", "0.75")
    check_abd(app, page_fruits(app))
    assert app.evaluate("document.getElementById('plot-torques').innerHTML") != torque
    before = shown(app)
    type_into(app, "in-lowest-z", "abc", state="invalid")
    assert "lowest.z: 'abc' is not a number" in app.evaluate(
        "document.getElementById('err-lowest').textContent"
    )
    assert shown(app) == before
    assert guard.foreign == [], f"requests leaving 127.0.0.1: {guard.foreign}"
    guard.check()
