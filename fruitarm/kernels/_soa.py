"""Compiled (numba) batch kernels that use the vector units across samples.

The scalar kernels of :mod:`._dynamics` and :mod:`._mass` run one sample after another, each
through the whole recursion: nothing for the SIMD lanes to share. Here the samples are taken in
blocks of :data:`B` (structure of arrays: every quantity of the recursion is a row of ``B``
lanes, one per sample) and every step of the recursion is a loop over the lanes, innermost and
free of branches that depend on the sample, which LLVM turns into vector instructions (AVX2 /
AVX-512 where the machine has them). Two things make that happen (issue 21; measured with LLVM's
``-pass-remarks=loop-vectorize``): the block scratch lives on the stack (:func:`._lanes.lanes3`),
because LLVM cannot tell ``np.empty`` arrays apart and gives up on a loop needing more than eight
run-time overlap checks; and a lane loop holds no branch around a load (both values are read,
then selected), no branch at the last link (row n of the block's sin/cos is (0, 1), so the step
from the link after it adds exact zeros) and no loop so small that LLVM unrolls it over the
lanes first (the motor terms are in the inward loop). Robots of more than :data:`._lanes.NMAX`
joints run the scalar code sample by sample. The joint angles' sin/cos come from :func:`sincos`, a
vectorisable polynomial (fdlibm's kernels after a two-term reduction by pi/2, within 1 ulp of the
C library; angles above :data:`BIG` rad go to ``math.sin``/``math.cos``). No fused multiply-add
is asked for: each lane does the IEEE operations of the scalar code in the same order, so a
sample's result differs from the scalar kernel's only through the last bit of a sin/cos
(~1e-16 relative; the tests hold it to 1e-14). The last ``N mod B`` samples of a call (all of
them when ``N < B``, so one sample is the scalar code bit for bit) run the scalar code.

Parameters: ``P`` the (n, NCOL) table of :func:`fruitarm.kernels.params`; ``V`` either the same
``P`` (every sample the same robot) or a lane table (nb, n, 10, B) of :func:`.layout.lanes`, one
robot per sample (the batches over robots of :mod:`fruitarm.batch`): each block of B robots'
masses, centres of mass and the inertias' upper triangle (:data:`.layout.BODY`; the whole tensor of
``P`` is :func:`.layout.upper`'s mirror of it) as one contiguous piece, read per sample by
:func:`pv` and prefetched :data:`._lanes.AHEAD` blocks ahead (:func:`._lanes.ahead`), so that a
batch reads its robots as one stream (a table (nb, n, 7, B) of the first :data:`.layout.DIAGONAL`
columns when no robot has a product of inertia: :func:`pv` reads the products as 0); ``L`` is ``P``
or the (nb, n, 2, B) lane table of the lengths a, d (:data:`.layout.LENGTHS`), ``W`` is ``P`` or
the (nb, n, 4, B) lane table of the motor inertia and friction (:data:`.layout.MOTOR`): a batch
whose robots share them reads ``P`` (10 or 7 columns per joint and sample from memory when they
share both); the joint types, twists, offsets and theta always come from ``P``; ``base`` is the
index in ``V`` of the call's first sample, a multiple of B (a thread's chunk of a batch reads its
robots in place; :func:`fruitarm.kernels.call` cuts the chunks at blocks), 0 for one robot. In the
block functions ``i0`` is the index in ``V`` of the block's first sample. Statuses as in
:mod:`._dynamics`.

Files: :mod:`._lanes` (blocks, parameter reads, sin/cos), :mod:`._soa_rne` (rne, gravload),
:mod:`._soa_mass` (inertia, accel); this module gathers them.

Imported only through :func:`fruitarm.kernels.jit`.

>>> import numpy as np; from fruitarm import puma560, QREADY, kernels
>>> P, _, g = kernels.params(puma560())
>>> q = np.tile(QREADY, (B, 1)); z = np.zeros_like(q); tau = np.empty_like(q)
>>> rne(P, P, P, P, 0, q, z, z, g, False, tau), tau.round(3)[-1, :3]
(0, array([ 0.   , 35.809,  1.28 ]))
"""

from __future__ import annotations

from ._lanes import BIG, NMAX, B, sincos
from ._soa_mass import accel, inertia
from ._soa_rne import gravload, rne

__all__ = ["accel", "B", "BIG", "gravload", "inertia", "NMAX", "rne", "sincos"]
