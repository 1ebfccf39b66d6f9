"""The Playwright fixtures of tests/browser.py keep their promises: pages at 1280 px and 390 px
(touch), a request leaving 127.0.0.1 is blocked and recorded, console and page errors are
recorded (and fail a test), a screenshot is written."""

from __future__ import annotations

import pytest

from browser import is_local, screenshot, serve

PAGE = """<!doctype html><html><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1"><title>t</title></head>
<body><p id="w"></p><script>
document.getElementById('w').textContent = window.innerWidth + ' ' + ('ontouchstart' in window);
</script></body></html>"""


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    folder = tmp_path_factory.mktemp("site")
    (folder / "index.html").write_text(PAGE)
    (folder / "foreign.html").write_text(
        PAGE.replace("<body>", '<body><img src="http://example.com/x.png">')
    )
    (folder / "noisy.html").write_text(
        PAGE.replace("<body>", "<body><script>console.error('boom'); undefinedFn();</script>")
    )
    with serve(folder) as base:
        yield base


def test_is_local():
    assert is_local("http://127.0.0.1:8000/a") and is_local("http://localhost/")
    assert is_local("data:text/plain,x") and is_local("about:blank")
    assert not is_local("https://cdn.example.org/x.js") and not is_local("http://127.0.0.2/")


def test_desktop_page(page, site):
    page.goto(site + "/index.html")
    assert page.locator("#w").inner_text() == "1280 false"


def test_phone_page(phone_page, site):
    phone_page.goto(site + "/index.html")
    assert phone_page.locator("#w").inner_text() == "390 true"


def test_foreign_request_is_blocked_and_recorded(page, guard, site):
    page.goto(site + "/foreign.html")
    page.wait_for_load_state("load")
    assert guard.foreign == ["http://example.com/x.png"]
    assert any("leaving 127.0.0.1" in p for p in guard.errors())
    with pytest.raises(pytest.fail.Exception, match="example.com"):
        guard.check()
    guard.clear()  # recorded on purpose: the test itself passes


def test_console_and_page_errors_are_recorded(page, guard, site):
    page.goto(site + "/noisy.html")
    page.wait_for_load_state("load")
    errors = guard.errors()
    assert any("console error: boom" in e for e in errors), errors
    assert any("page error" in e and "undefinedFn" in e for e in errors), errors
    guard.allow("boom|undefinedFn")
    guard.check()


def test_screenshot(page, site, tmp_path):
    page.goto(site + "/index.html")
    path = screenshot(page, tmp_path / "shot.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
