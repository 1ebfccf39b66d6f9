"""Scratch arrays on the stack of the compiled kernel that asks for them.

Why: LLVM knows that a stack object is distinct from every other array, so a loop that reads and
writes several scratch arrays vectorises as written (and the values it reads stay in registers
across its stores). Arrays from ``np.empty`` are pointers LLVM cannot tell apart: it would need a
run-time overlap check per pair, gives up past eight ("too many memory checks", LLVM's
``-pass-remarks-analysis=loop-vectorize``) and runs such a loop one element at a time.

Call :func:`stack` once per kernel call, outside any loop: the memory lives until that kernel
returns (never return the array or keep it). Imported only through :func:`fruitarm.kernels.jit`.
"""

from __future__ import annotations

from llvmlite import ir
from numba import carray, njit, types
from numba.extending import intrinsic

__all__ = ["stack", "stack3"]

_inline = njit(cache=True, nogil=True, error_model="numpy", inline="always")


@intrinsic
def _alloca(_typingctx, size):
    """A pointer to ``size`` float64 on the stack of the kernel that calls it (64-byte aligned)."""

    def codegen(context, builder, signature, args):
        n = builder.sext(args[0], ir.IntType(64)) if args[0].type.width < 64 else args[0]
        p = builder.alloca(ir.DoubleType(), size=n)
        p.align = 64
        return p

    return types.CPointer(types.float64)(size), codegen


@_inline
def stack(rows, cols):
    """A (rows, cols) float64 array, uninitialised, on the stack of the calling kernel."""
    return carray(_alloca(rows * cols), (rows, cols))


@_inline
def stack3(rows, cols, depth):
    """A (rows, cols, depth) float64 array, uninitialised, on the stack of the calling kernel
    (made by ``carray`` with its shape, not by a reshape: numba's reshape works the strides out
    at run time, and a loop over an array of unknown strides does not vectorise)."""
    return carray(_alloca(rows * cols * depth), (rows, cols, depth))
