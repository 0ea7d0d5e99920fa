"""scipy's BLAS and LAPACK routines for the small dense systems of the inner loops (an IK
iteration's 7 x 7, a cube fit's 4 x 4), imported on first use: scipy.linalg costs 0.2-0.5 s
to import, which a command that solves nothing does not pay. Called directly they cost ~2 us,
where numpy's linalg.solve costs 10-12 us of checks and dispatch on a 4 x 4 system."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any


@functools.cache
def lapack() -> tuple[Callable[..., Any], Callable[..., Any]]:
    """(dsyrk, dposv): the upper triangle of alpha A A^T + beta C (of alpha A^T A + beta C
    with trans=1), and (c, x, info) of H x = b for a symmetric positive definite H read
    from its upper triangle (info > 0: H is not positive definite)."""
    from scipy.linalg.blas import dsyrk
    from scipy.linalg.lapack import dposv

    return dsyrk, dposv
