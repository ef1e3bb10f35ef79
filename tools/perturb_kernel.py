"""Kernel start-up file of ``tools/perturbation_probe.py`` (run with IPython's ``exec_files``).

Wraps numpy's and scipy's dense linear-algebra entry points so that every floating-point
array argument is multiplied entry by entry by ``1 + delta * u`` with ``u`` uniform in
[-1, 1] (symmetric and Hermitian matrices stay so; zeros stay zeros).  ``delta`` comes from
``VIBKIT_PERTURB`` (e.g. ``2e-14``, about 90 units of rounding), the random stream from
``VIBKIT_PERTURB_SEED``.  This models the inputs arriving rounded differently, as on another
machine; a printed digit that does not move under it is at least ``delta / eps`` times above
that source of noise.  It does not model the normwise backward error of the algorithms
themselves (``eps * ||A||``, which matters for ill-conditioned eigenvalues such as the first
frequency of a fine FEM mesh, ``eps * lambda_max / lambda_1``): estimate those separately.
"""

import functools
import os

import numpy as np
import scipy.linalg

_DELTA = float(os.environ.get("VIBKIT_PERTURB", "0"))
_RNG = np.random.default_rng(int(os.environ.get("VIBKIT_PERTURB_SEED", "0")))


def _perturb(a):
    if not isinstance(a, np.ndarray) or a.dtype.kind not in "fc" or a.size == 0:
        return a
    u = _RNG.uniform(-1.0, 1.0, a.shape)
    if a.ndim >= 2 and a.shape[-1] == a.shape[-2] and np.array_equal(a, np.swapaxes(a, -1, -2).conj()):
        u = 0.5 * (u + np.swapaxes(u, -1, -2))
    return a * (1.0 + _DELTA * u)


def _wrap(module, name):
    original = getattr(module, name, None)
    if original is None or getattr(original, "_perturbed", False):
        return

    @functools.wraps(original)
    def wrapper(*args, **kwargs):
        args = [_perturb(a) for a in args]
        kwargs = {k: _perturb(v) for k, v in kwargs.items()}
        return original(*args, **kwargs)

    wrapper._perturbed = True
    setattr(module, name, wrapper)


if _DELTA:
    for _name in ("solve", "eig", "eigh", "eigvals", "eigvalsh", "inv", "cholesky", "det", "lstsq", "svd", "qr"):
        _wrap(np.linalg, _name)
    for _name in ("solve", "eig", "eigh", "eigvals", "eigvalsh", "inv", "cholesky", "cho_factor", "cho_solve",
                  "lu_factor", "lu_solve", "solve_banded", "solveh_banded", "solve_triangular", "qr", "expm",
                  "eig_banded", "eigh_tridiagonal", "null_space"):
        _wrap(scipy.linalg, _name)
