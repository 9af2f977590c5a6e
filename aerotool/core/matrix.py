"""Matrix analysis for the exercises of notes section 5.1: det, inverse, eigenvalues, rank.

A is invertible if and only if det A != 0 (notes 5.1, "Fact"). With floating point
numbers "det A = 0" has to be decided with a tolerance; two routes are used:

- every entry an integer (exercises 21 and 22): exact rational arithmetic (Gauss-Jordan
  elimination over :class:`fractions.Fraction`), so det, rank, invertibility and the
  inverse are exact;
- otherwise numpy: rank from the singular values with numpy's default tolerance
  (largest singular value x max(m, n) x machine epsilon), invertible iff the rank is full,
  det by LU factorization and the inverse by solving A X = I.

Eigenvalues always come from numpy (LAPACK).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike, NDArray

from aerotool.core.errors import InputError

EXACT_LIMIT = 10**15
"""Integer entries up to this size are analysed exactly."""


@dataclass(frozen=True)
class MatrixAnalysis:
    """What section 5.1 asks of a matrix.

    Attributes
    ----------
    matrix : ndarray, shape (m, n)
    square : bool
    rank : int
    exact : bool
        True if det, rank and inverse were found in exact rational arithmetic.
    determinant : float or None
        None unless square.
    invertible : bool
        Square and of full rank (det != 0).
    inverse : ndarray, shape (n, n), or None
    inverse_exact : tuple of tuple of Fraction, or None
        The inverse as fractions, when `exact` and invertible.
    eigenvalues : ndarray of complex, shape (n,), or None
        None unless square; sorted by real part, then imaginary part.
    condition_number : float or None
        2-norm condition number (inf if singular); None unless square.
    """

    matrix: NDArray[np.float64]
    square: bool
    rank: int
    exact: bool
    determinant: float | None
    invertible: bool
    inverse: NDArray[np.float64] | None
    inverse_exact: tuple[tuple[Fraction, ...], ...] | None
    eigenvalues: NDArray[np.complex128] | None
    condition_number: float | None


def _exact(rows: list[list[Fraction]]) -> tuple[int, Fraction | None, list[list[Fraction]] | None]:
    """Gauss-Jordan elimination over fractions: rank, det (square), inverse (if any)."""
    m, n = len(rows), len(rows[0])
    square = m == n
    a = [r[:] + ([Fraction(int(i == j)) for j in range(m)] if square else []) for i, r in enumerate(rows)]
    det = Fraction(1)
    rank = 0
    for col in range(n):
        pivot = next((r for r in range(rank, m) if a[r][col] != 0), None)
        if pivot is None:
            det = Fraction(0)
            continue
        if pivot != rank:
            a[rank], a[pivot] = a[pivot], a[rank]
            det = -det
        p = a[rank][col]
        det *= p
        a[rank] = [v / p for v in a[rank]]
        for r in range(m):
            if r != rank and a[r][col] != 0:
                f = a[r][col]
                a[r] = [v - f * w for v, w in zip(a[r], a[rank])]
        rank += 1
        if rank == m:
            # remaining columns cannot add rank; a square matrix is then invertible
            break
    if not square:
        return rank, None, None
    if rank < n:
        return rank, Fraction(0), None
    return rank, det, [r[n:] for r in a]


def analyze_matrix(values: ArrayLike) -> MatrixAnalysis:
    """Determinant, invertibility, inverse, eigenvalues and rank of a matrix (notes 5.1).

    Parameters
    ----------
    values : array_like, shape (m, n)
        Finite real numbers.

    Raises
    ------
    InputError
        Not a non-empty 2-D array of finite numbers.
    """
    a = np.asarray(values, dtype=float)
    if a.ndim != 2 or a.size == 0:
        raise InputError(f"matrix: expected a non-empty 2-D matrix, got shape {a.shape}")
    if not np.isfinite(a).all():
        raise InputError("matrix: every entry must be a finite number")
    m, n = a.shape
    square = m == n
    exact = bool(np.all(a == np.round(a)) and np.abs(a).max() <= EXACT_LIMIT)
    eig = None
    cond = None
    if square:
        w = np.linalg.eigvals(a)
        # rounding noise around an exact zero (e.g. 9.8e-17 for an integer singular matrix)
        tiny = 1e-12 * max(float(np.abs(a).max()), 1.0)
        w = np.where(np.abs(w.real) < tiny, 0.0, w.real) + 1j * np.where(np.abs(w.imag) < tiny, 0.0, w.imag)
        eig = w[np.lexsort((w.imag, w.real))].astype(complex)
    inverse_exact = None
    if exact:
        rank, det_f, inv_f = _exact([[Fraction(int(v)) for v in row] for row in a])
        det = None if det_f is None else float(det_f)
        inverse = None if inv_f is None else np.array([[float(v) for v in r] for r in inv_f])
        if inv_f is not None:
            inverse_exact = tuple(tuple(r) for r in inv_f)
    else:
        rank = int(np.linalg.matrix_rank(a))
        try:
            with np.errstate(all="raise"):
                det = float(np.linalg.det(a)) if square else None
                inverse = np.linalg.solve(a, np.eye(n)) if square and rank == n else None
        except FloatingPointError:
            raise InputError("the matrix entries are too large or too small for floating point "
                             "(the determinant or the inverse overflows); expected entries within about "
                             "1e-150 .. 1e150") from None
        if square and rank < n:
            det = 0.0  # the computed value is rounding noise of an exactly singular matrix
    invertible = square and rank == n
    if square:
        cond = float(np.linalg.cond(a)) if invertible else float("inf")
    return MatrixAnalysis(
        matrix=a, square=square, rank=rank, exact=exact, determinant=det, invertible=invertible,
        inverse=inverse, inverse_exact=inverse_exact, eigenvalues=eig, condition_number=cond,
    )
