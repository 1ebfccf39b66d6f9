"""Timing of the inverse kinematics: closed-form ``ikine_all`` over 10,000 poses and numerical
``ikine`` over the thesis's 36-sample trajectory (chapter 3), against a damped-Newton loop written
with Pinocchio (``pin.log6`` error, frame Jacobian), the standard Pinocchio IK example.

    python benchmarks/ikine.py

Everything is measured in this one run on this machine and printed; nothing is asserted.
(Target for ikine_all: under 50 ms for 10,000 poses.)
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from timing import best_of

import fruitarm as fa
from fruitarm.kinematics import fkine
from fruitarm.models.results import thesis_results, thesis_vector
from fruitarm.pinocchio import to_pinocchio


def pin_ik(model, poses, q0, tol=1e-10, damp=1e-12, itmax=500):
    """Warm-started damped Newton on ``log6(oMf^-1 oMdes)`` in the tool frame (Pinocchio
    example)."""
    data = model.createData()
    fid = model.getFrameId("tool")
    q, out = np.array(q0, dtype=float), []
    for T in poses:
        target = pin.SE3(T)
        for _ in range(itmax):
            pin.framesForwardKinematics(model, data, q)
            iMd = data.oMf[fid].actInv(target)
            err = pin.log6(iMd).vector
            if np.linalg.norm(err) < tol:
                break
            J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL)
            J = -pin.Jlog6(iMd.inverse()) @ J
            q = pin.integrate(model, q, -J.T @ np.linalg.solve(J @ J.T + damp * np.eye(6), err))
        else:
            raise RuntimeError("pinocchio IK did not converge")
        out.append(q.copy())
    return np.array(out)


def main():
    rng = np.random.default_rng(0)
    robot = fa.puma560()
    N = 10_000
    T = fkine(robot, rng.uniform(-np.pi, np.pi, (N, 6)))
    t = best_of(lambda: fa.ikine_all(robot, T))
    print(
        f"ikine_all, {N} poses x 8 branches: {t * 1e3:8.1f} ms  "
        f"({t / N * 1e6:.2f} us/pose; target < 50 ms)"
    )

    res = thesis_results()
    steps = len(fa.matlab_range(0, res["ch3.t.step"]["value"], res["ch3.t.end"]["value"]))
    TR01 = fa.ctraj(
        fkine(robot, fa.QREADY), fa.transl(thesis_vector("ch3.ik.p")), steps, s="linear"
    )
    ours = best_of(lambda: fa.ikine(robot, TR01), 3)
    model = to_pinocchio(robot)
    ref = best_of(lambda: pin_ik(model, TR01, np.zeros(6)), 3)
    q, qp = fa.ikine(robot, TR01), pin_ik(model, TR01, np.zeros(6))
    print(
        f"ikine, thesis trajectory ({steps} samples, q0 = 0): {ours * 1e3:8.1f} ms  "
        f"({ours / steps * 1e3:.2f} ms/sample)"
    )
    print(
        f"pinocchio damped Newton, same trajectory:     {ref * 1e3:8.1f} ms  "
        f"(pin/ours = {ref / ours:.2f}; "
        f"max |q - q_pin| at the end = {np.abs(q[-1] - qp[-1]).max():.1e} rad)"
    )
    print("q(36) =", np.array2string(q[-1], precision=4, suppress_small=True))


if __name__ == "__main__":
    main()
