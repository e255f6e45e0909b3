"""Chapter 5: ARX identification, the thesis's (and MATLAB's) least-squares workflow.

Polynomials follow the workbook convention: 1-D arrays of coefficients in
ascending powers of z^-1, ``A[0] == 1`` and ``B`` carrying its delay as
``nk`` leading zeros, so that ``len(B) == nk + nb``.  The model is

    A(q^-1) y(t) = B(q^-1) u(t) + e(t).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import control
import numpy as np
import pandas as pd
from scipy import signal, stats
from scipy.linalg import solve_triangular

from . import checks, poly

#: feedback taps of maximum-length linear feedback shift registers, by register length
_LFSR_TAPS = {2: (2, 1), 3: (3, 2), 4: (4, 3), 5: (5, 3), 6: (6, 5), 7: (7, 6), 8: (8, 6, 5, 4), 9: (9, 5),
              10: (10, 7), 11: (11, 9), 12: (12, 11, 10, 4), 13: (13, 12, 11, 8), 14: (14, 13, 12, 2),
              15: (15, 14), 16: (16, 15, 13, 4), 17: (17, 14), 18: (18, 11)}


def _order(name, value, minimum):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")
    return int(value)


def prbs(n, amplitude=1.0, clock=1, seed=0, register=None):
    """A pseudo-random binary sequence of +-amplitude, in the spirit of MATLAB's ``idinput(n, 'prbs')``.

    Parameters
    ----------
    n : int
        Number of samples.
    amplitude : float
        The two levels are +amplitude and -amplitude (zero mean over a period).
    clock : int
        Samples per bit (the clock period): the signal can switch only every ``clock`` samples.
    seed : int
        Chooses the shift register's non-zero starting state.
    register : int, optional
        Length of the maximum-length shift register (period 2^register - 1 bits);
        default: the shortest whose period covers ``n / clock`` bits, at least 6.

    Returns
    -------
    numpy.ndarray
        n samples of +-amplitude.

    Examples
    --------
    >>> u = prbs(12, amplitude=2.0, clock=3, seed=1)
    >>> sorted(set(u.tolist())), len(u)
    ([-2.0, 2.0], 12)
    >>> bool(np.all(u[0:3] == u[0]))
    True
    """
    n = _order("n", n, 1)
    clock = _order("clock", clock, 1)
    amplitude = checks.positive("amplitude", amplitude)
    bits = -(-n // clock)
    if register is None:
        register = max(6, int(np.ceil(np.log2(bits + 1))))
    if register not in _LFSR_TAPS:
        raise ValueError(f"register must be one of {sorted(_LFSR_TAPS)}, got {register!r}")
    taps = _LFSR_TAPS[register]
    rng = np.random.default_rng(seed)
    state = [int(b) for b in rng.integers(0, 2, register)]
    if not any(state):
        state[0] = 1
    out = np.empty(bits)
    for i in range(bits):
        out[i] = state[-1]
        fb = 0
        for tp in taps:
            fb ^= state[tp - 1]
        state = [fb] + state[:-1]
    return np.repeat(amplitude * (2 * out - 1), clock)[:n]


def _check_data(u, y, names=("u", "y")):
    out = []
    for name, v in zip(names, (u, y)):
        try:
            out.append(checks.array(name, v))
        except ValueError as exc:
            if "NaN" in str(exc):
                a = np.asarray(v, dtype=float)
                raise ValueError(f"{name} holds NaN or inf at sample {int(np.flatnonzero(~np.isfinite(a))[0])}") from None
            raise
    u, y = out
    if u.size != y.size:
        raise ValueError(f"{names[0]} and {names[1]} must have the same length, got {u.size} and {y.size}")
    return u, y


def regressors(u, y, na, nb, nk):
    """The ARX regression: rows phi(t) = [-y(t-1) .. -y(t-na), u(t-nk) .. u(t-nk-nb+1)] and targets y(t).

    Built with array slices (no Python loop over samples).

    Parameters
    ----------
    u, y : array_like
        Input and output.
    na, nb, nk : int
        The structure.

    Returns
    -------
    tuple of numpy.ndarray
        (Phi, y): the regression matrix and its targets.

    Examples
    --------
    >>> Phi, Y = regressors(np.arange(5.0), np.arange(5.0) * 10, 1, 1, 1)
    >>> Phi.tolist(), Y.tolist()
    ([[-0.0, 0.0], [-10.0, 1.0], [-20.0, 2.0], [-30.0, 3.0]], [10.0, 20.0, 30.0, 40.0])
    """
    na, nb, nk = _order("na", na, 0), _order("nb", nb, 1), _order("nk", nk, 1)
    u, y = _check_data(u, y)
    start = max(na, nk + nb - 1)
    if len(y) <= start:
        raise ValueError(f"u and y must be longer than {start} samples for this structure, got {len(y)}")
    n = len(y)
    cols = [-y[start - i:n - i] for i in range(1, na + 1)] + [u[start - nk - j:n - nk - j] for j in range(nb)]
    return np.column_stack(cols), y[start:]


@dataclass
class ARXModel:
    """An identified ARX model with its statistics.

    Parameters
    ----------
    A, B : numpy.ndarray
        The identified polynomials.
    Ts : float
        Sampling time (s).
    na, nb, nk : int
        The structure.
    cov : numpy.ndarray
        Covariance of the parameters.
    loss : float
        Mean squared equation error.
    n : int
        Samples used.
    residuals : numpy.ndarray, optional
        The equation errors (the output errors for ``method="oe"``).
    method : str
        ``"arx"`` (least squares, :func:`arx`) or ``"oe"`` (output error, :func:`oe`: A is then the output-error
        model's F).

    Attributes
    ----------
    A, B : numpy.ndarray
        Polynomials in z^-1 (``A[0] == 1``; ``B`` with ``nk`` leading zeros).
    Ts : float
        Sampling time (s).
    na, nb, nk : int
    cov : numpy.ndarray
        Covariance of the parameters [a1..ana, b(nk)..b(nk+nb-1)].
    loss : float
        Mean squared equation error (MATLAB's loss function V).
    n : int
        Number of equations used.
    """

    A: np.ndarray
    B: np.ndarray
    Ts: float
    na: int
    nb: int
    nk: int
    cov: np.ndarray
    loss: float
    n: int
    residuals: np.ndarray = field(repr=False, default=None)
    method: str = "arx"

    @property
    def theta(self) -> np.ndarray:
        return np.concatenate([self.A[1:], self.B[self.nk:]])

    @property
    def se(self) -> np.ndarray:
        """Standard errors of :attr:`theta`."""
        return np.sqrt(np.diag(self.cov))

    @property
    def n_params(self) -> int:
        return self.na + self.nb

    @property
    def fpe(self) -> float:
        """Akaike's final prediction error V (1 + d/N) / (1 - d/N)."""
        d, N = self.n_params, self.n
        return self.loss * (1 + d / N) / (1 - d / N)

    @property
    def aic(self) -> float:
        """Akaike's information criterion N log V + 2 d."""
        return self.n * np.log(self.loss) + 2 * self.n_params

    def tf(self) -> control.TransferFunction:
        """The model as a python-control discrete transfer function B/A in z."""
        return poly.to_tf(self.B, self.A, self.Ts)

    def poles(self):
        return self.tf().poles()

    def zeros(self):
        return self.tf().zeros()

    def dcgain(self) -> float:
        return dc_gain(self.A, self.B)

    def simulate(self, u):
        """Simulated (noise-free) output to input ``u``: y = B/A u from rest."""
        return simulate(self.A, self.B, u)


def arx(u, y, na, nb, nk, Ts) -> ARXModel:
    """Least-squares ARX fit of A(q^-1) y = B(q^-1) u + e.

    Parameters
    ----------
    u, y : array_like
        Input and output, 1-D, same length, finite.
    na : int
        Number of A coefficients after the leading 1 (>= 0).
    nb : int
        Number of B coefficients (>= 1).
    nk : int
        Input delay in samples (>= 1: the workbook's models are strictly proper).
    Ts : float
        Sampling time (s): a recording's own (the thesis's notebooks pass :data:`rgo.data.TS`).

    Returns
    -------
    ARXModel
        The identified model with its covariance and loss, both from one QR factorisation of the regression.

    Raises
    ------
    ValueError
        Different lengths, NaN or inf, negative orders, nk = 0, too few samples,
        or an input that does not excite the system (a singular regression).

    Examples
    --------
    >>> A, B = np.array([1, -0.5]), np.array([0, 1.0, 0.3])
    >>> u = prbs(200, seed=3)
    >>> m = arx(u, simulate(A, B, u), na=1, nb=2, nk=1, Ts=0.1)
    >>> np.allclose(m.A, A) and np.allclose(m.B, B) and len(m.B) == m.nk + m.nb
    True
    >>> arx(np.ones(50), np.ones(50), 1, 2, 1, 0.1)
    Traceback (most recent call last):
    ...
    ValueError: u is constant: it cannot excite the system
    """
    na, nb = _order("na", na, 0), _order("nb", nb, 1)
    if isinstance(nk, (int, np.integer)) and not isinstance(nk, bool) and nk == 0:
        raise ValueError("nk must be >= 1: the workbook's convention has at least one sample of delay (B[0] == 0)")
    nk = _order("nk", nk, 1)
    Ts = checks.positive("Ts", Ts)
    u, y = _check_data(u, y)
    d = na + nb
    start = max(na, nk + nb - 1)
    if y.size - start <= d:
        raise ValueError(f"too few samples: {y.size} samples give {y.size - start} equations for {d} parameters")
    if np.ptp(u) == 0:
        raise ValueError("u is constant: it cannot excite the system")
    Phi, Y = regressors(u, y, na, nb, nk)
    # one factorisation for the estimate and its covariance: [Phi Y] = Q [R z; 0 rho] (Q never formed), theta =
    # R^-1 z, (Phi^T Phi)^-1 = R^-1 R^-T; R's singular values are Phi's, which judge the rank (the normal equations
    # are never formed)
    Raug = _r_factor(np.column_stack([Phi, Y]))
    R, z = Raug[:d, :d], Raug[:d, d]
    sv = np.linalg.svd(R, compute_uv=False)
    if not sv[-1] >= 1e-10 * sv[0]:
        rank = int(np.sum(sv >= 1e-10 * sv[0]))
        raise ValueError(f"the regression is singular (rank {rank} of {d}): the input does not excite the system "
                         "enough for this structure")
    theta = solve_triangular(R, z)
    Rinv = solve_triangular(R, np.eye(d))
    resid = Y - Phi @ theta
    N = Y.size
    loss = float(resid @ resid / N)
    s2 = resid @ resid / (N - d)
    cov = s2 * (Rinv @ Rinv.T)
    A = np.concatenate([[1.0], theta[:na]])
    B = np.concatenate([np.zeros(nk), theta[na:]])
    return ARXModel(A, B, float(Ts), na, nb, nk, cov, loss, N, resid)


def _r_factor(M, block=2048):
    """The R of M's QR factorisation (rows' signs aside), Q never formed: the blocks of ``block`` rows each
    factorised at once (numpy's batched QR), then their stacked R's once more (a tall-skinny QR, as stable as one
    QR of M and several times faster for M of 10^5 rows)."""
    n, d = M.shape
    k = n // block if n >= 2 * block else 0
    if not k:
        return np.linalg.qr(M, mode="r")
    Rs = np.linalg.qr(M[: k * block].reshape(k, block, d), mode="r")
    return np.linalg.qr(np.concatenate([Rs.reshape(-1, d), M[k * block:]]), mode="r")


def oe(u, y, nb, nf, nk, Ts) -> ARXModel:
    """Output-error fit of y = B(q^-1) / F(q^-1) u + e (MATLAB's ``oe(data, [nb nf nk])``): consistent when the noise
    is on the output, where least-squares ARX is biased.

    The parameters minimise the simulation error ||y - B/F u||^2 (scipy's ``least_squares``, Levenberg-Marquardt
    from the ARX estimate of the same orders), with the Jacobian of the simulated output computed by filtering; the
    covariance is s^2 (J^T J)^-1 from the Jacobian's SVD, right for white output noise.

    Parameters
    ----------
    u, y : array_like
        Input and output.
    nb : int
        Number of B coefficients (>= 1).
    nf : int
        Number of F coefficients after the leading 1 (>= 1).
    nk : int
        Input delay in samples (>= 1).
    Ts : float
        Sampling time (s).

    Returns
    -------
    ARXModel
        With ``method="oe"``: ``A`` is F, ``na`` is nf, ``loss`` the mean squared output error.

    Examples
    --------
    >>> F, B = np.array([1, -0.7]), np.array([0, 0.5])
    >>> u = prbs(400, seed=2)
    >>> m = oe(u, simulate(F, B, u), 1, 1, 1, Ts=1.0)
    >>> np.round(m.A, 6).tolist(), np.round(m.B, 6).tolist(), m.method
    ([1.0, -0.7], [0.0, 0.5], 'oe')
    """
    from scipy import optimize
    nb, nf, nk = _order("nb", nb, 1), _order("nf", nf, 1), _order("nk", nk, 1)
    start_model = arx(u, y, nf, nb, nk, Ts)
    u, y = _check_data(u, y)
    start = max(nf, nk + nb - 1)
    d = nf + nb

    def split(theta):
        return np.r_[1.0, theta[:nf]], np.r_[np.zeros(nk), theta[nf:]]

    def resid(theta):
        F, B = split(theta)
        return (y - signal.lfilter(B, F, u))[start:]

    def jac(theta):
        F, B = split(theta)
        yhat = signal.lfilter(B, F, u)
        cols = [signal.lfilter(np.r_[np.zeros(i + 1), 1.0], F, yhat) for i in range(nf)]    # -d yhat / d f_i
        cols += [-signal.lfilter(np.r_[np.zeros(nk + j), 1.0], F, u) for j in range(nb)]    # -d yhat / d b_j
        return np.column_stack(cols)[start:]

    sol = optimize.least_squares(resid, start_model.theta, jac=jac, method="lm", xtol=1e-12, ftol=1e-12)
    F, B = split(sol.x)
    if np.any(np.abs(np.roots(F)) >= 1):
        raise ValueError("the output-error fit found an unstable F: its simulated output has no meaning (try other "
                         "orders or the ARX model)")
    e = resid(sol.x)
    N = e.size
    s2 = e @ e / (N - d)
    cov = s2 * inverse_gram(jac(sol.x))
    return ARXModel(F, B, float(Ts), nf, nb, nk, cov, float(e @ e / N), N, e, "oe")


def inverse_gram(Phi) -> np.ndarray:
    """(Phi^T Phi)^-1 from the singular value decomposition of Phi, V S^-2 V^T: the unscaled covariance of a least-squares
    fit, without forming Phi^T Phi (whose condition number is cond(Phi) squared: at cond(Phi) = 1e9 the normal
    equations' inverse has no correct digit left).

    Parameters
    ----------
    Phi : array_like
        The regression matrix, (N, d) with N >= d and full column rank.

    Returns
    -------
    numpy.ndarray
        The (d, d) matrix.

    Examples
    --------
    >>> inverse_gram([[2.0, 0.0], [0.0, 0.5], [0.0, 0.0]]).tolist()
    [[0.25, 0.0], [0.0, 4.0]]
    """
    Phi = checks.array("Phi", Phi, ndim=2)
    if Phi.shape[0] < Phi.shape[1]:
        raise ValueError(f"Phi must be an N x d regression matrix with N >= d >= 1, got shape {Phi.shape}")
    _, sv, Vt = np.linalg.svd(Phi, full_matrices=False)
    if not sv[-1] > 0:
        raise ValueError("Phi is rank deficient: its parameters have no finite covariance")
    return (Vt.T / sv ** 2) @ Vt


def simulate(A, B, u):
    """Output of B/A (polynomials in z^-1) to input u from rest, with scipy's ``lfilter``.

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    u : array_like
        The input.

    Returns
    -------
    numpy.ndarray
        The output.

    Examples
    --------
    >>> simulate([1, -0.5], [0, 1], [1, 0, 0, 0]).tolist()
    [0.0, 1.0, 0.5, 0.25]
    """
    A, B = poly.check("A", A, monic=True), poly.check("B", B)
    return signal.lfilter(B, A, checks.array("u", u))


def compare(A, B, u, y, initial="estimate"):
    """The model's output beside a measured one and its fit, as MATLAB's ``compare`` gives them.

    The model B/A is simulated over the input (no measured output enters the simulation) and judged by
    :func:`fit_percent`. With ``initial="estimate"`` (``compare``'s default) its initial state is the one that
    fits the measured output best in least squares: the model's free responses from each of its ``max(len(A),
    len(B)) - 1`` initial states (scipy's ``lfilter`` from a unit initial condition) are fitted to what the
    simulation from rest leaves over. A lightly damped model needs it: from rest, its first hundreds of samples
    are its own transient, not the recording's. ``initial="zero"`` simulates from rest.

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    u, y : array_like
        The input and the measured output, 1-D, the same length (at least 2 samples).
    initial : str
        ``"estimate"`` or ``"zero"``.

    Returns
    -------
    yhat : numpy.ndarray
        The model's output.
    fit : float
        Its fit (%).

    Examples
    --------
    >>> u = [1.0, 0, 0, 0, 0]
    >>> y = simulate([1, -0.5], [0, 1], u) + 2.0 * 0.5 ** np.arange(1, 6)    # started from y[-1] = 2
    >>> float(round(compare([1, -0.5], [0, 1], u, y)[1], 9))
    100.0
    >>> round(compare([1, -0.5], [0, 1], u, y, initial="zero")[1], 1)
    -11.0
    """
    A, B = poly.check("A", A, monic=True), poly.check("B", B)
    u, y = _check_data(u, y)
    if initial not in ("estimate", "zero"):
        raise ValueError(f"initial must be 'estimate' (the initial state fitted) or 'zero' (from rest), got {initial!r}")
    yhat = signal.lfilter(B, A, u)
    n = max(A.size, B.size) - 1
    if initial == "estimate" and n:
        zero = np.zeros(u.size)
        free = np.column_stack([signal.lfilter(B, A, zero, zi=np.eye(n)[i])[0] for i in range(n)])
        yhat = yhat + free @ np.linalg.lstsq(free, y - yhat, rcond=None)[0]
    return yhat, fit_percent(y, yhat)


def dc_gain(A, B) -> float:
    """B(1)/A(1), the steady-state gain of B/A.

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.

    Returns
    -------
    float
        B(1)/A(1).

    Examples
    --------
    >>> round(dc_gain([1, -0.0495], [0, 0.8387, -0.0412]), 4)
    0.839
    """
    A, B = poly.check("A", A, monic=True), poly.check("B", B)
    if poly.vanishes_at_one(A):
        raise ValueError(f"A(1) = {A.sum():.3g}, zero to rounding: the model has a pole at z = 1 (an integrator), no "
                         "finite DC gain")
    return float(B.sum() / A.sum())


def fit_percent(y, yhat) -> float:
    """MATLAB ``compare``'s fit: 100 (1 - ||y - yhat|| / ||y - mean(y)||).

    Parameters
    ----------
    y : array_like
        The measured output.
    yhat : array_like
        The model's output.

    Returns
    -------
    float
        The fit (%).

    Examples
    --------
    >>> fit_percent([0.0, 1, 2, 3], [0.0, 1, 2, 3])
    100.0
    """
    y, yhat = checks.array("y", y, min_size=2), checks.array("yhat", yhat, min_size=2)
    if y.shape != yhat.shape:
        raise ValueError(f"y and yhat must have the same length, got {y.size} and {yhat.size}")
    if np.ptp(y) == 0:
        raise ValueError("y is constant: the fit is measured against its variation")
    return float(100 * (1 - np.linalg.norm(y - yhat) / np.linalg.norm(y - y.mean())))


def gain_crossing(A, B, Ts, f_Hz):
    """The model's gain, the magnitude of B/A, on the frequencies ``f_Hz`` and where it first falls through 1 (0 dB): the crossover
    frequency §5.2 reads off Figs 5.12-5.16, as the last frequency of ``f_Hz`` before the fall.

    Parameters
    ----------
    A, B : array_like
        The model, in ascending powers of z^-1 (B with its delay as leading zeros).
    Ts : float
        Sampling time (s).
    f_Hz : array_like
        Increasing frequencies (Hz), up to the Nyquist frequency.

    Returns
    -------
    tuple
        (gain on ``f_Hz`` as a numpy array, the frequency of ``f_Hz`` just before the gain first falls below 1, or
        NaN).

    Examples
    --------
    >>> gain, f_c = gain_crossing([1, -0.5], [0, 1], 0.04, np.array([0.1, 1.0, 5.0, 12.0]))
    >>> f_c
    5.0
    """
    A, B = poly.check("A", A, monic=True), poly.check("B", B)
    Ts = checks.positive("Ts", Ts)
    f_Hz = checks.array("f_Hz", f_Hz)
    if np.any(f_Hz < 0) or np.any(np.diff(f_Hz) <= 0):
        raise ValueError("f_Hz must be increasing non-negative frequencies (Hz)")
    mag = np.abs(poly.to_tf(B, A, Ts)(np.exp(1j * 2 * np.pi * f_Hz * Ts)))
    below = np.flatnonzero((mag[:-1] >= 1) & (mag[1:] < 1))
    return mag, float(f_Hz[below[0]]) if below.size else float("nan")


def order_scan(u_est, y_est, u_val, y_val, na_range, nb_range, nk_range, Ts):
    """Loss on estimation and validation data over a grid of (na, nb, nk), like ``arxstruc``.

    The validation loss is the mean squared one-step prediction error of the
    model estimated on the estimation data.

    Parameters
    ----------
    u_est, y_est : array_like
        Estimation data.
    u_val, y_val : array_like
        Validation data.
    na_range, nb_range, nk_range : iterable of int
        The structures tried (the thesis's scan: 1-6, 1-6, 1-3); nk the delay, estimated with the rest.
    Ts : float
        Sampling time (s): the recording's own (the thesis's notebooks pass :data:`rgo.data.TS`).

    Returns
    -------
    pandas.DataFrame
        Columns na, nb, nk, n_params, loss_est, loss_val, fpe, aic (FPE and AIC of the estimation fit, beside the
        validation loss), sorted by loss_val.
    """
    u_est, y_est = _check_data(u_est, y_est, ("u_est", "y_est"))
    u_val, y_val = _check_data(u_val, y_val, ("u_val", "y_val"))
    Ts = checks.positive("Ts", Ts)
    rows = []
    for na, nb, nk in itertools.product(na_range, nb_range, nk_range):
        m = arx(u_est, y_est, na, nb, nk, Ts)
        Phi, Y = regressors(u_val, y_val, na, nb, nk)
        e = Y - Phi @ m.theta
        rows.append((na, nb, nk, na + nb, m.loss, float(e @ e / e.size), m.fpe, m.aic))
    return pd.DataFrame(rows, columns=["na", "nb", "nk", "n_params", "loss_est", "loss_val", "fpe", "aic"]).sort_values(
        ["loss_val", "n_params"], ignore_index=True)


def select_structure(scan: pd.DataFrame, tolerance: float = 0.05):
    """The smallest structure whose validation loss is within ``tolerance`` of the best (``selstruc`` by hand).

    Parameters
    ----------
    scan : pandas.DataFrame
        :func:`order_scan`'s table.
    tolerance : float
        Relative margin over the best validation loss.

    Returns
    -------
    tuple of int
        (na, nb, nk).
    """
    best = scan.loss_val.min()
    ok = scan[scan.loss_val <= best * (1 + tolerance)].sort_values(["n_params", "loss_val"])
    r = ok.iloc[0]
    return int(r.na), int(r.nb), int(r.nk)


@dataclass(frozen=True)
class ResidualTest:
    """Residual autocorrelation and input cross-correlation with a confidence band, and the portmanteau tests of
    both.

    The band (``+- z / sqrt(N)``, MATLAB ``resid``'s) is for the plot: *every* one of 25 lags inside a 95 % band is
    a far stricter test than 95 % (a true model passes it about 0.95^25 = 28 % of the time), so the verdicts
    :attr:`white` and :attr:`independent` come from the portmanteau statistics, which accept a true model at their
    stated level: Ljung-Box's Q = N (N + 2) sum_k r_k^2 / (N - k) over lags 1..m (chi-squared with m - na degrees
    of freedom for an ARX model's equation errors, m for an output-error model's), and for the input the
    cross-correlations r_eu(k), k = 0..m - 1, weighed by the input's own correlation (S = N r^T R_u^-1 r,
    chi-squared with m - nb degrees of freedom: the fit makes nb of them vanish), so that a coloured input (a sweep)
    is judged fairly.

    Parameters
    ----------
    lags, cross_lags : numpy.ndarray
        The lags of the two correlations.
    autocorr, crosscorr : numpy.ndarray
        The normalised correlations.
    band : float
        Half-width of the confidence band.
    level : float
        Its confidence level.
    whiteness_stat, whiteness_dof, whiteness_p : float, int, float
        Ljung-Box's Q, its degrees of freedom and its p-value.
    independence_stat, independence_dof, independence_p : float, int, float
        The cross-correlation statistic S, its degrees of freedom and its p-value.
    """

    lags: np.ndarray
    autocorr: np.ndarray
    cross_lags: np.ndarray
    crosscorr: np.ndarray
    band: float
    level: float
    whiteness_stat: float = float("nan")
    whiteness_dof: int = 0
    whiteness_p: float = float("nan")
    independence_stat: float = float("nan")
    independence_dof: int = 0
    independence_p: float = float("nan")

    @property
    def autocorr_ok(self) -> bool:
        """True when every residual autocorrelation at lags >= 1 lies inside the band (strict: see the class)."""
        return bool(np.all(np.abs(self.autocorr[1:]) <= self.band))

    @property
    def crosscorr_ok(self) -> bool:
        """True when every cross-correlation lies inside the band (strict: see the class)."""
        return bool(np.all(np.abs(self.crosscorr) <= self.band))

    @property
    def white(self) -> bool:
        """The residuals pass Ljung-Box's test at the level: p >= 1 - level."""
        return bool(self.whiteness_p >= 1 - self.level)

    @property
    def independent(self) -> bool:
        """The residuals pass the cross-correlation test at the level: p >= 1 - level."""
        return bool(self.independence_p >= 1 - self.level)


def residual_test(model: ARXModel, u, y, max_lag=25, level=0.95) -> ResidualTest:
    """Whiteness of the residuals and their independence of the input (MATLAB's ``resid``).

    Parameters
    ----------
    level : float
        Confidence level of the band +- z / sqrt(N); the thesis used 95 %, MATLAB's default is 99 %.
    model : ARXModel
        The model.
    u, y : array_like
        The data to test it on.
    max_lag : int
        Largest lag.

    Returns
    -------
    ResidualTest
        The correlations and the band.
    """
    if not isinstance(model, ARXModel):
        raise TypeError(f"model must be an ARXModel (as arx returns), got {type(model).__name__}")
    level = checks.real("level", level)
    if not 0 < level < 1:
        raise ValueError(f"level must be in (0, 1), got {level!r}")
    max_lag = _order("max_lag", max_lag, 1)
    u, y = _check_data(u, y)
    if max_lag >= u.size - max(model.na, model.nk + model.nb - 1):
        raise ValueError(f"max_lag must be below the number of residuals, got {max_lag}")
    if getattr(model, "method", "arx") == "oe":
        start = max(model.na, model.nk + model.nb - 1)
        e = (y - simulate(model.A, model.B, u))[start:]
    else:
        Phi, Y = regressors(u, y, model.na, model.nb, model.nk)
        e = Y - Phi @ model.theta
    uu = u[len(u) - len(e):]
    e0, u0 = e - e.mean(), uu - uu.mean()
    N = e.size
    lags = np.arange(max_lag + 1)
    re = np.array([e0[k:] @ e0[:N - k] for k in lags]) / (e0 @ e0)
    cl = np.arange(-max_lag, max_lag + 1)
    norm = np.sqrt((e0 @ e0) * (u0 @ u0))
    rue = np.array([(e0[k:] @ u0[:N - k]) if k >= 0 else (e0[:N + k] @ u0[-k:]) for k in cl]) / norm
    band = stats.norm.ppf(0.5 + level / 2) / np.sqrt(N)
    # Ljung-Box over lags 1..m
    m = max_lag
    Q = float(N * (N + 2) * np.sum(re[1:] ** 2 / (N - lags[1:])))
    dof_w = max(m - (model.na if getattr(model, "method", "arx") == "arx" else 0), 1)
    # the cross-correlations e(t) u(t - k), k = 0..m - 1, weighed by the input's autocorrelation
    ru = np.array([u0[k:] @ u0[:N - k] for k in range(m)]) / (u0 @ u0)
    Ru = ru[np.abs(np.subtract.outer(np.arange(m), np.arange(m)))]
    r = rue[max_lag: max_lag + m]                                 # lags 0..m - 1 of cl
    S = float(N * r @ np.linalg.solve(Ru, r))
    dof_i = max(m - sum(1 for j in range(model.nb) if 0 <= model.nk + j < m), 1)
    return ResidualTest(lags, re, cl, rue, float(band), level, Q, int(dof_w), float(stats.chi2.sf(Q, dof_w)),
                        S, int(dof_i), float(stats.chi2.sf(S, dof_i)))


def rounding_study(A, B, half_ulp=5e-5, n=20000, seed=0) -> pd.DataFrame:
    """What rounding to the printed digits can do: coefficients perturbed uniformly by up to +-half_ulp.

    The leading 1 of A and B's leading zeros are exact.  Poles and DC gains are
    computed on a stack of companion matrices (no Python loop over draws).

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    half_ulp : float
        Half a unit in the last printed digit.
    n : int
        Perturbed models drawn.
    seed : int
        Random seed.

    Returns
    -------
    pandas.DataFrame
        One row per draw: ``max_pole`` (largest pole magnitude), ``dc_gain`` and
        ``zero0``, ``zero1``... (zero magnitudes, largest first).
    """
    A, B = poly.check("A", A, monic=True), poly.check("B", B)
    half_ulp, n = checks.positive("half_ulp", half_ulp), _order("n", n, 1)
    if A.size < 2:
        raise ValueError("A must have at least one coefficient after its leading 1 (a pole to perturb)")
    rng = np.random.default_rng(seed)
    dA = rng.uniform(-half_ulp, half_ulp, (n, A.size - 1))
    nzb = np.flatnonzero(B != 0)
    if not nzb.size:
        raise ValueError("B must have a non-zero coefficient (a gain to perturb)")
    dB = np.zeros((n, B.size))
    dB[:, nzb] = rng.uniform(-half_ulp, half_ulp, (n, nzb.size))
    a = A[1:] + dA
    b = B + dB
    k = a.shape[1]
    comp = np.zeros((n, k, k))
    comp[:, 0, :] = -a
    comp[:, np.arange(1, k), np.arange(k - 1)] = 1.0
    maxp = np.abs(np.linalg.eigvals(comp)).max(axis=1)
    a1 = 1 + a.sum(axis=1)
    out = {"max_pole": maxp, "dc_gain": b.sum(axis=1) / a1}
    bz = b[:, nzb[0]:nzb[-1] + 1]
    if bz.shape[1] > 1:   # zeros: companion matrices of B / its leading coefficient
        m = bz.shape[1] - 1
        cz = np.zeros((n, m, m))
        cz[:, 0, :] = -bz[:, 1:] / bz[:, :1]
        cz[:, np.arange(1, m), np.arange(m - 1)] = 1.0
        zm = np.sort(np.abs(np.linalg.eigvals(cz)), axis=1)[:, ::-1]
        for k in range(m):
            out[f"zero{k}"] = zm[:, k]
    return pd.DataFrame(out)


def _digit_edits(x: float, decimals: int = 4):
    """Single-typo variants of a printed number: a sign flip, two adjacent digits swapped, one digit changed."""
    text = f"{abs(x):.{decimals}f}"
    sign = -1.0 if x < 0 else 1.0
    out = {("sign flip", -x)}
    digits = [i for i, ch in enumerate(text) if ch.isdigit()]
    for i, j in zip(digits, digits[1:]):
        if text[i] != text[j]:
            s = list(text)
            s[i], s[j] = s[j], s[i]
            out.add((f"digits {text[i]}{text[j]} swapped", sign * float("".join(s))))
    for i in digits:
        for d in "0123456789":
            if d != text[i]:
                s = list(text)
                s[i] = d
                out.add((f"digit {text[i]} -> {d}", sign * float("".join(s))))
    return sorted(out, key=lambda kv: (kv[0], kv[1]))


def typo_candidates(A, B, pole_magnitudes, dc_gain_printed, names=None, top=5) -> pd.DataFrame:
    """Search single-coefficient typos that would make a printed model agree with its printed poles and DC gain.

    Each coefficient of A (after the 1) and of B (non-zero entries) is edited
    one at a time by :func:`_digit_edits`; the mismatch is the largest relative
    difference between the sorted pole magnitudes and the printed ones, and the
    relative DC-gain difference.

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    pole_magnitudes : array_like
        The printed pole magnitudes.
    dc_gain_printed : float
        The printed DC gain.
    names : list of str, optional
        A name for each coefficient, A[1]..A[na] then B[0]..B[nb] (``len(A) - 1 + len(B)`` names), shown in the
        ``coefficient`` column; default ``"A[1]"``, ..., ``"B[0]"``, ....
    top : int
        Candidates kept.

    Returns
    -------
    pandas.DataFrame
        The ``top`` edits by combined mismatch, the printed model's own row first.
    """
    A, B = poly.check("A", A, monic=True), poly.check("B", B)
    target = np.sort(checks.array("pole_magnitudes", pole_magnitudes))[::-1]
    dc_gain_printed = checks.real("dc_gain_printed", dc_gain_printed)
    if dc_gain_printed == 0:
        raise ValueError("dc_gain_printed must be non-zero: the DC mismatch is relative to it")
    top = _order("top", top, 1)
    default = [f"A[{i}]" for i in range(1, A.size)] + [f"B[{i}]" for i in range(B.size)]
    if names is None:
        names = default
    elif isinstance(names, str) or len(names) != len(default) or not all(isinstance(n, str) for n in names):
        raise ValueError(f"names must be {len(default)} strings, one per coefficient A[1]..A[{A.size - 1}], "
                         f"B[0]..B[{B.size - 1}], got {names!r}")
    label_of = dict(zip(default, names))

    def score(a, b):
        p = np.sort(np.abs(np.roots(a)))[::-1][:target.size]
        g = b.sum() / a.sum()
        return float(np.max(np.abs(p - target) / np.maximum(target, 1e-3))), float(abs(g - dc_gain_printed) / abs(dc_gain_printed)), p, g

    rows = []
    base = score(A, B)
    rows.append({"edit": "as printed", "coefficient": "", "printed": np.nan, "edited": np.nan,
                 "pole_mismatch": base[0], "dc_mismatch": base[1], "max_pole": base[2][0], "dc_gain": base[3]})
    coeffs = [("A", i) for i in range(1, A.size)] + [("B", i) for i in np.flatnonzero(B)]
    for which, i in coeffs:
        src = A if which == "A" else B
        for label, v in _digit_edits(src[i]):
            a, b = A.copy(), B.copy()
            (a if which == "A" else b)[i] = v
            pm, dm, p, g = score(a, b)
            rows.append({"edit": label, "coefficient": label_of[f"{which}[{i}]"], "printed": src[i], "edited": v,
                         "pole_mismatch": pm, "dc_mismatch": dm, "max_pole": p[0], "dc_gain": g})
    df = pd.DataFrame(rows)
    df["mismatch"] = df[["pole_mismatch", "dc_mismatch"]].max(axis=1)
    return pd.concat([df.iloc[:1], df.iloc[1:].sort_values("mismatch").head(top)], ignore_index=True)
