"""Arithmetic that gives the same bits on every machine that runs it.

numpy hands a matrix product (``@``, ``dot``, ``convolve``) to BLAS and a solve or an inverse
to LAPACK, and OpenBLAS picks its kernels when it loads, by the CPU it finds: a Haswell
kernel sums a dot product in another order than a Prescott one and fuses multiplies into
adds, so the last bits differ. numpy also picks SIMD versions of ``exp``, ``sin`` and ``cos``
by the CPU (AVX-512 machines get numpy's own, others the C library's). A walk is a feedback
loop through a contact simulation, and a last-bit difference at its start grows into another
walk (docs/biped.md, "Same walks on every machine"). Everything on a walk's path (the gait
plan, the IK, the inference engine, the learner) therefore computes with the functions here:

- products and sums as elementwise multiplications and numpy's sum along one axis, whose
  order depends only on the arrays' shapes;
- small solves and inverses by Gaussian elimination with partial pivoting, in a fixed order;
- ``exp``, ``sin`` and ``cos`` of arrays through Python's ``math``, the C library's functions,
  which PyBullet also uses.

What is left to the machine is the C library itself (glibc chooses an FMA version of its
``sin``, ``exp`` ... where the CPU has FMA, every x86-64 CPU since 2013) and PyBullet's own
build: both belong to the simulator as much as to lnhd (docs/biped.md says what that means
for the figures).
"""

from __future__ import annotations

import math

import numpy as np

from lnhd_cli.errors import WorkError


class SingularMatrix(WorkError):
    """A matrix :func:`solve` or :func:`inverse` was given has no inverse."""


# ----------------------------------------------------------------------------- products
def matmul(a, b) -> np.ndarray:
    """``a @ b`` for 1-D and 2-D arrays, each entry the sum over the shared axis in its order
    (numpy's ``sum`` along an axis: the same order for the same shapes on every machine)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.ndim == 1 and b.ndim == 1:
        return (a * b).sum()
    if a.ndim == 2 and b.ndim == 1:
        return (a * b[None, :]).sum(axis=1)
    if a.ndim == 1 and b.ndim == 2:
        return (a[:, None] * b).sum(axis=0)
    if a.ndim == 2 and b.ndim == 2:
        if a.shape[1] != b.shape[0]:
            raise ValueError(f"matmul: shapes {a.shape} and {b.shape} do not chain")
        return (a[:, :, None] * b[None, :, :]).sum(axis=1)
    raise ValueError(f"matmul takes 1-D and 2-D arrays, not {a.ndim}-D and {b.ndim}-D")


def convolve(signal, kernel) -> np.ndarray:
    """The full convolution of two 1-D arrays (``np.convolve``'s default mode), each output
    the sum over the kernel's taps in their order."""
    signal, kernel = np.asarray(signal, dtype=float), np.asarray(kernel, dtype=float)
    if not len(signal) or not len(kernel):
        raise ValueError("convolve: both arrays must be non-empty")
    out = np.zeros(len(signal) + len(kernel) - 1)
    for j, tap in enumerate(kernel.tolist()):
        out[j:j + len(signal)] += tap * signal
    return out


# ----------------------------------------------------------------------------- solving
def solve(a, b) -> np.ndarray:
    """x with ``a x = b`` (``b`` a vector or the columns of a matrix), by Gaussian elimination
    with partial pivoting; :class:`SingularMatrix` where a pivot is 0 or not finite."""
    a = np.array(a, dtype=float)
    x = np.array(b, dtype=float)
    n = a.shape[0]
    if a.shape != (n, n) or x.shape[0] != n:
        raise ValueError(f"solve: a must be square and b as long as it ({a.shape}, {x.shape})")
    vector = x.ndim == 1
    x = x.reshape(n, -1)
    for column in range(n):
        pivot = column + int(np.argmax(np.abs(a[column:, column])))
        if not (math.isfinite(a[pivot, column]) and a[pivot, column] != 0.0):
            raise SingularMatrix(f"a {n} x {n} matrix without an inverse (column {column + 1})")
        if pivot != column:
            a[[column, pivot]] = a[[pivot, column]]
            x[[column, pivot]] = x[[pivot, column]]
        below = a[column + 1:, column] / a[column, column]
        a[column + 1:, column:] -= below[:, None] * a[column, column:][None, :]
        x[column + 1:] -= below[:, None] * x[column][None, :]
    for row in range(n - 1, -1, -1):
        rest = (a[row, row + 1:][:, None] * x[row + 1:]).sum(axis=0)
        x[row] = (x[row] - rest) / a[row, row]
    return x[:, 0] if vector else x


def inverse(a) -> np.ndarray:
    """The inverse of the square matrix ``a`` (:func:`solve` against the identity)."""
    a = np.asarray(a, dtype=float)
    return solve(a, np.eye(a.shape[0]))


def least_squares_inverse(a, damping: float = 1e-12) -> np.ndarray:
    """For a square ``a`` that may be singular: ``(aT a + d I)^-1 aT`` with ``d`` ``damping``
    times the mean of aT a's diagonal, a regularised pseudo-inverse (the least-squares step
    of a singular Jacobian, the same on every machine)."""
    a = np.asarray(a, dtype=float)
    normal = matmul(a.T, a)
    scale = damping * max(float(np.trace(normal)) / len(normal), 1e-300)
    return solve(normal + scale * np.eye(len(normal)), a.T)


# ----------------------------------------------------------------------------- functions
def _exp_or_inf(value: float) -> float:
    try:
        return math.exp(value)
    except OverflowError:  # numpy's exp gives inf there (beyond about 709.78)
        return math.inf


_exp, _sin, _cos = (np.frompyfunc(f, 1, 1) for f in (_exp_or_inf, math.sin, math.cos))


def _apply(function, x) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    return np.asarray(function(x), dtype=float) if x.ndim else np.float64(function(float(x)))


def exp(x) -> np.ndarray:
    """``e ** x`` elementwise, by the C library (``math.exp``), not numpy's SIMD version."""
    return _apply(_exp, x)


def sin(x) -> np.ndarray:
    """``sin`` elementwise, by the C library (``math.sin``)."""
    return _apply(_sin, x)


def cos(x) -> np.ndarray:
    """``cos`` elementwise, by the C library (``math.cos``)."""
    return _apply(_cos, x)


# ----------------------------------------------------------------------------- control
def solve_discrete_are(a, b, q, r, *, iterations: int = 200) -> np.ndarray:
    """The stabilising solution P of the discrete algebraic Riccati equation
    ``P = aT P a - aT P b (r + bT P b)^-1 bT P a + q``, by the structured doubling algorithm
    (Chu, Fan and Lin 2005; quadratic convergence), with this module's solve and products:
    scipy's ``solve_discrete_are`` calls LAPACK, whose results differ in their last bits from
    one BLAS kernel to another. :class:`WorkError` if it does not converge."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    n = a.shape[0]
    g = matmul(b, solve(np.atleast_2d(np.asarray(r, dtype=float)), b.T))
    h = np.asarray(q, dtype=float).copy()
    identity = np.eye(n)
    with np.errstate(over="ignore", invalid="ignore"):  # a diverging iteration is the answer
        return _doubling(a, g, h, identity, iterations)


def _doubling(a, g, h, identity, iterations: int) -> np.ndarray:
    for _ in range(iterations):
        w = identity + matmul(g, h)
        w_a, w_g = solve(w, a), solve(w, g)
        h_next = h + matmul(matmul(a.T, h), w_a)
        g = g + matmul(matmul(a, w_g), a.T)
        a = matmul(a, w_a)
        h_next, g = 0.5 * (h_next + h_next.T), 0.5 * (g + g.T)
        if not np.isfinite(h_next).all():
            break
        change = float(np.abs(h_next - h).max())
        h = h_next
        if change <= 1e-15 * float(np.abs(h).max()):
            return h
    raise WorkError("the discrete Riccati equation did not converge (no stabilising solution)")
