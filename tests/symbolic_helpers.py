"""Shared helpers of the symbolic tests: evaluate sympy matrices at many numeric states."""

import numpy as np
import sympy as sp


def evaluate(M, symbols, values):
    """Entries of sympy Matrix ``M`` at the rows of ``values`` (N, len(symbols)) -> (N,
    *M.shape)."""
    values = np.atleast_2d(np.asarray(values, dtype=float))
    out = np.empty((values.shape[0],) + M.shape)
    for idx in np.ndindex(*M.shape):
        f = sp.lambdify(symbols, M[idx], "numpy")
        out[(slice(None),) + idx] = np.broadcast_to(f(*values.T), values.shape[:1])
    return out


def states(n, N, seed):
    """N random states (q, qd, qdd), each (N, n): angles in [-pi, pi], rates in [-3, 3]."""
    rng = np.random.default_rng(seed)
    return (
        rng.uniform(-np.pi, np.pi, (N, n)),
        rng.uniform(-3, 3, (N, n)),
        rng.uniform(-3, 3, (N, n)),
    )
