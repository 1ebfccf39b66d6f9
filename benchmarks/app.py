"""Timings of the designer app and the orchard mode. Run: ``.venv/bin/python benchmarks/app.py``.

Targets of issue 11: one input changed -> the page's data (a, b, d, warnings, the pick cycle's
angle and torque curves, the peak-torque and motor tables, the 3-D scene) back in < 0.5 s,
measured as the HTTP round trip to a running app on 127.0.0.1 (the browser's drawing of the SVG
plots and the canvas adds a few ms); an orchard of 1,000 trees designed in < 5 s. The app's pick
cycle (closed-form angles along the lines) is also timed against the ikine one it replaces.
"""

from __future__ import annotations

import json
import sys
import threading
import time
import urllib.request
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import best

from fruitarm.app.designer_app import make_server
from fruitarm.designer import design_arm, load_fruits
from fruitarm.designer.cycle import pick_cycle
from fruitarm.designer.orchard import Orchard, design_orchard


def random_orchard(n: int, rng) -> Orchard:
    """``n`` trees: the bundled trees, scaled by U(0.8, 1.2) and moved by up to 0.1 m."""
    base = [load_fruits(t).array() for t in ("peach", "citrus")]
    pts = []
    while len(pts) < n:
        p = base[len(pts) % 2] * rng.uniform(0.8, 1.2) + rng.uniform(-0.1, 0.1, (5, 3))
        p[:, 0] = np.maximum(p[:, 0], 0.0)
        if (
            p[0, 2] >= p[:, 2].max()
            and p[1, 2] <= p[:, 2].min()
            and p[2, 1] <= p[:, 1].min()
            and p[3, 1] >= p[:, 1].max()
            and p[4, 0] >= p[:, 0].max()
        ):
            pts.append(p)
    return Orchard(tuple(f"t{i}" for i in range(n)), np.array(pts), tuple(range(2, n + 2)))


def main():
    d = design_arm(load_fruits("peach"))
    t_ik, _ = best(d.pick_cycle, repeat=3)
    t_cf, _ = best(lambda: pick_cycle(d.robot, d.points(), d.names, ik="closed"), repeat=5)
    print(f"pick cycle, ikine paths              {1e3 * t_ik:8.1f} ms")
    print(
        f"pick cycle, closed-form paths (app)  {1e3 * t_cf:8.1f} ms   ({t_ik / t_cf:.0f}x faster)"
    )

    server = make_server(0)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/api/design"
    fruits = load_fruits("peach").as_dict()
    times = []
    for i in range(20):
        fruits["front"][0] = 0.61 + 0.005 * i  # one coordinate changed per request
        data = json.dumps({"fruits": fruits}).encode()
        headers = {"Content-Type": "application/json", "Origin": server.url.rstrip("/")}
        req = urllib.request.Request(url, data=data, method="POST", headers=headers)
        t0 = time.perf_counter()
        body = json.loads(urllib.request.urlopen(req).read())
        times.append(time.perf_counter() - t0)
        assert body["ok"], body
    server.shutdown()
    server.server_close()
    t = 1e3 * np.array(times[1:])
    print(
        f"app update (HTTP round trip)         {np.median(t):8.1f} ms median, {t.max():.1f} ms "
        "max   (target < 500 ms)"
    )

    orchard = random_orchard(1000, np.random.default_rng(0))
    t_o, r = best(lambda: design_orchard(orchard, cover=0.9), repeat=1)
    print(
        f"orchard of 1,000 trees               {1e3 * t_o:8.1f} ms   (target < 5000 ms); "
        f"cover 0.9: a = {r.cover.a:.3f} m reaches {int(r.cover.trees_reached.sum())} trees, "
        f"average a = {r.average.a:.3f} m reaches {int(r.average.trees_reached.sum())}"
    )


if __name__ == "__main__":
    main()
