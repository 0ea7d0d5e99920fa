"""The inner loops' LAPACK routines: imported once, and solving as numpy does."""

from __future__ import annotations

import numpy as np
from robobasis.core._lapack import lapack


def test_the_routines_are_fetched_once_and_solve_as_numpy(rng: np.random.Generator) -> None:
    """lapack() gives the same routines on every call; dsyrk's upper triangle and dposv's
    solution of a symmetric positive definite system are numpy's, and dposv says when a
    system is not positive definite (info > 0), which the cube fit's step relies on."""
    assert lapack() is lapack()
    dsyrk, dposv = lapack()
    J, b = rng.normal(size=(6, 7)), rng.normal(size=7)
    H = dsyrk(1.0, J, beta=0.1, c=np.eye(7), trans=1)
    expected = J.T @ J + 0.1 * np.eye(7)
    assert np.allclose(np.triu(H), np.triu(expected), rtol=1e-13)
    _, x, info = dposv(H, b)
    assert info == 0
    assert np.allclose(x, np.linalg.solve(expected, b), rtol=1e-10)
    assert dposv(np.diag([1.0, 0.0, 2.0]), np.ones(3))[2] > 0
    assert dposv(np.diag([1.0, -1.0, 2.0]), np.ones(3))[2] > 0
