"""Fixtures shared by the tests: the Playwright browser pages of tests/browser.py (read its
docstring for the API: ``page``, ``phone_page``, ``guard``)."""

from __future__ import annotations

import pytest

from browser import CHROMIUM, DESKTOP, FLAGS, PHONE, Guard, chromium_or_skip, guarded_page


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    """pytest-playwright's launch options: Debian's Chromium with our flags, never a download."""
    chromium_or_skip()
    return {
        **browser_type_launch_args,
        "executable_path": CHROMIUM,
        "headless": True,
        "chromium_sandbox": False,
        "args": FLAGS,
    }


@pytest.fixture(scope="session")
def browser_type(playwright):
    """Chromium only (the one browser on the machine), whatever ``--browser`` says."""
    return playwright.chromium


@pytest.fixture
def guard():
    """What the test's pages did wrong; anything recorded fails the test at its end."""
    g = Guard()
    yield g
    g.check()


@pytest.fixture
def page(browser, guard):
    """A 1280 x 900 px page: no request leaves 127.0.0.1, console and page errors fail."""
    with guarded_page(browser, guard, DESKTOP) as p:
        yield p


@pytest.fixture
def phone_page(browser, guard):
    """A 390 x 844 px mobile page with touch, with the guarantees of ``page``."""
    with guarded_page(browser, guard, PHONE) as p:
        yield p
