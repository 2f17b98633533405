"""Finite-key secret key length of decoy-state BB84: Lim, Curty, Walenta, Xu, Zbinden, PRA 89, 022307 (2014).

The protocol (their Sec. II): three intensities mu1 > mu2 + mu3, mu2 > mu3 >= 0 chosen
with probabilities p1, p2, p3; bases X (key) and Z (test) chosen by both ends with
probabilities q_X and 1 - q_X; the key comes from the X detections of all three
intensities, the phase error is estimated from the Z detections. For a block with
n_{X,k} detections and m_{X,k} errors in X at intensity k (and n_{Z,k}, m_{Z,k} in Z),
their Eqs. (1)-(5):

    l = floor( s_X0 + s_X1 - s_X1 h(phi_X) - lambda_EC - 6 log2(21/eps_sec) - log2(2/eps_cor) ),
    n^±_{X,k} = e^k / p_k [ n_{X,k} ± sqrt(n_X / 2 ln(21/eps_sec)) ],
    s_X0 >= tau_0 (mu2 n^-_{X,mu3} - mu3 n^+_{X,mu2}) / (mu2 - mu3),
    s_X1 >= tau_1 mu1 [n^-_{X,mu2} - n^+_{X,mu3} - (mu2^2 - mu3^2)/mu1^2 (n^+_{X,mu1} - s_X0/tau_0)]
            / (mu1 (mu2 - mu3) - mu2^2 + mu3^2),
    v_Z1 <= tau_1 (m^+_{Z,mu2} - m^-_{Z,mu3}) / (mu2 - mu3),
    phi_X <= v_Z1/s_Z1 + gamma(eps_sec, v_Z1/s_Z1, s_Z1, s_X1),
    gamma(a, b, c, d) = sqrt( (c + d)(1 - b) b / (c d ln 2) log2( (c + d)/(c d (1 - b) b) 21^2/a^2 ) ),

with tau_n = sum_k p_k e^(-k) k^n / n! and m^± defined as n^± with m_Z. Here
lambda_EC is what the error correction actually disclosed (the block-level
simulation measures it with Cascade) or f_EC n_X h(E_X) (their Sec. IV).
The protocol is eps_cor + eps_sec secure; defaults eps_sec = 1e-9, eps_cor = 1e-15
(they fix eps_sec = kappa l with kappa = 1e-15; :func:`lim_kappa_length` does that).

The expected counts of a block of N pulses on a :class:`~qsdc_ros.link.model.LinkModel`:
n_{X,k} = N p_k q_X^2 Q_k, m_{X,k} = N p_k q_X^2 E_k Q_k, and likewise with (1 - q_X)^2
for Z. ``N = math.inf`` gives the asymptotic rate of the same three-intensity protocol
(the dashed curve of their Fig. 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import minimize

from .keyrate import binary_entropy
from .model import Intensities, LinkModel

#: the 21 in eps/21: the number of error terms their secrecy composes (their Eq. (B4))
TERMS = 21


@dataclass(frozen=True)
class FiniteKeyParameters:
    """What the two ends agree on besides the hardware.

    Attributes
    ----------
    intensities : Intensities, optional
        mu1, mu2, mu3 (photons per pulse); the link model's when None.
    probabilities : tuple of float
        p1, p2, p3 of choosing each intensity (dimensionless, summing to 1).
    basis_x : float
        q_X, probability of the key basis X at each end (dimensionless).
    eps_sec : float
        Secrecy parameter (dimensionless).
    eps_cor : float
        Correctness parameter (dimensionless): the verification hash discloses log2(2/eps_cor) bits.

    The default probabilities and q_X are near the optimum of a GYS link at 25-50 km with
    N = 1e10 (:func:`optimise`); small blocks want more decoys and a smaller q_X.
    """

    intensities: Intensities | None = None
    probabilities: tuple[float, float, float] = (0.4, 0.45, 0.15)
    basis_x: float = 0.85
    eps_sec: float = 1e-9
    eps_cor: float = 1e-15

    def __post_init__(self):
        if len(self.probabilities) != 3 or min(self.probabilities) < 0.0 or \
                abs(sum(self.probabilities) - 1.0) > 1e-9:
            raise ValueError(f"three intensity probabilities summing to 1 are needed, got {self.probabilities}")
        if not 0.0 < self.basis_x < 1.0:
            raise ValueError(f"basis_x must lie in (0, 1), got {self.basis_x}")
        if not (0.0 < self.eps_sec < 1.0 and 0.0 < self.eps_cor < 1.0):
            raise ValueError(f"eps_sec and eps_cor must lie in (0, 1), got {self.eps_sec}, {self.eps_cor}")

    def levels(self, model: LinkModel) -> tuple[float, float, float]:
        """(mu1, mu2, mu3) photons per pulse: these parameters' intensities, else the model's."""
        return (self.intensities or model.intensities).as_tuple()


@dataclass(frozen=True)
class Counts:
    """Detections and errors of one block, per intensity (index 0, 1, 2 = mu1, mu2, mu3) and basis.

    Expected counts are floats, drawn counts whole numbers; ``pulses`` is N, the pulses sent.
    """

    pulses: float
    n_x: tuple[float, float, float]
    m_x: tuple[float, float, float]
    n_z: tuple[float, float, float]
    m_z: tuple[float, float, float]

    @property
    def key_bits(self) -> float:
        """n_X: detections in the key basis (the post-processing block size), bits."""
        return float(sum(self.n_x))

    @property
    def qber_x(self) -> float:
        """E_X = m_X / n_X (dimensionless); nan without detections."""
        n = self.key_bits
        return float(sum(self.m_x)) / n if n else math.nan

    @property
    def qber_z(self) -> float:
        """E_Z = m_Z / n_Z (dimensionless); nan without detections."""
        n = float(sum(self.n_z))
        return float(sum(self.m_z)) / n if n else math.nan


@dataclass(frozen=True)
class FiniteKeyResult:
    """The bounds of Eqs. (1)-(5) for one block and the key length they allow.

    Attributes
    ----------
    counts : Counts
    s_x0, s_x1, s_z1 : float
        Lower bounds on the vacuum and single-photon detections in X, and the single-photon detections in Z.
    v_z1 : float
        Upper bound on the single-photon errors in Z.
    phase_error : float
        phi_X, upper bound on the single-photon phase error rate in X (dimensionless).
    leaked_ec : float
        lambda_EC, bits disclosed by error correction.
    bits : float
        The bound of Eq. (1) before rounding down and clipping at 0 (bits; per pulse when asymptotic).
    length : int
        l, secret bits of the block (0 when the bound is not positive).
    per_pulse : float
        l / N (bits per pulse).
    """

    counts: Counts
    s_x0: float
    s_x1: float
    s_z1: float
    v_z1: float
    phase_error: float
    leaked_ec: float
    bits: float
    length: int
    per_pulse: float


def expected_counts(model: LinkModel, params: FiniteKeyParameters, pulses: float) -> Counts:
    """The mean counts of a block of ``pulses`` pulses (N; math.inf for the asymptotic limit) on ``model``."""
    qx, qz = params.basis_x ** 2, (1.0 - params.basis_x) ** 2
    gains = [model.gain(k) for k in params.levels(model)]
    errors = [model.error_gain(k) for k in params.levels(model)]
    scale = 1.0 if math.isinf(pulses) else float(pulses)
    per = [scale * p for p in params.probabilities]
    def weighted(basis: float, values) -> tuple:
        return tuple(w * basis * v for w, v in zip(per, values, strict=True))

    return Counts(pulses, weighted(qx, gains), weighted(qx, errors), weighted(qz, gains), weighted(qz, errors))


def _tau(levels, probabilities, n: int) -> float:
    return sum(p * math.exp(-k) * k ** n / math.factorial(n) for k, p in zip(levels, probabilities, strict=True))


def _bounded(counts, levels, probabilities, deviation: float, sign: int) -> list[float]:
    """n^±_k = e^k / p_k (n_k ± deviation) for each intensity (inf where p_k = 0).

    The lower one is clipped at 0: the expected count it bounds is never negative, so the
    bound max(0, n - deviation) holds with the same probability (Lim et al. do not write it).
    """
    return [math.exp(k) / p * max(0.0, n + sign * deviation) if p > 0.0 else math.inf
            for n, k, p in zip(counts, levels, probabilities, strict=True)]


def _vacuum_and_single(n, levels, probabilities, deviation: float) -> tuple[float, float]:
    """(s_0, s_1) lower bounds of Eqs. (2) and (3) for the detections ``n`` of one basis."""
    mu1, mu2, mu3 = levels
    lo, hi = _bounded(n, levels, probabilities, deviation, -1), _bounded(n, levels, probabilities, deviation, +1)
    tau0, tau1 = _tau(levels, probabilities, 0), _tau(levels, probabilities, 1)
    s0 = max(0.0, tau0 * (mu2 * lo[2] - mu3 * hi[1]) / (mu2 - mu3))
    s1 = tau1 * mu1 * (lo[1] - hi[2] - (mu2 ** 2 - mu3 ** 2) / mu1 ** 2 * (hi[0] - s0 / tau0)) \
        / (mu1 * (mu2 - mu3) - mu2 ** 2 + mu3 ** 2)
    return s0, max(0.0, s1)


def gamma(a: float, b: float, c: float, d: float) -> float:
    """The sampling term gamma(a, b, c, d) of Eq. (5) (dimensionless); inf where it is undefined."""
    if c <= 0.0 or d <= 0.0 or not 0.0 < b < 1.0:
        return math.inf
    inner = (c + d) / (c * d * (1.0 - b) * b) * TERMS ** 2 / a ** 2
    return math.sqrt((c + d) * (1.0 - b) * b / (c * d * math.log(2.0)) * max(0.0, math.log2(inner)))


def key_length(counts: Counts, levels: tuple[float, float, float], params: FiniteKeyParameters,
               leaked_ec: float) -> FiniteKeyResult:
    """The secret key length of Eqs. (1)-(5) for observed (or expected) ``counts``.

    Parameters
    ----------
    counts : Counts
        Detections and errors of the block; with ``counts.pulses`` infinite the deviations vanish
        and the counts are per pulse (the asymptotic limit).
    levels : (float, float, float)
        mu1, mu2, mu3 (photons per pulse).
    params : FiniteKeyParameters
    leaked_ec : float
        lambda_EC, bits disclosed by error correction (per pulse when asymptotic).

    Returns
    -------
    FiniteKeyResult
    """
    mu1, mu2, mu3 = levels
    if not (mu1 > mu2 + mu3 and mu2 > mu3 >= 0.0):
        raise ValueError(f"intensities must satisfy mu1 > mu2 + mu3, mu2 > mu3 >= 0; got {levels}")
    p = params.probabilities
    asymptotic = math.isinf(counts.pulses)
    log_term = math.log(TERMS / params.eps_sec)
    dev_x = 0.0 if asymptotic else math.sqrt(sum(counts.n_x) / 2.0 * log_term)
    dev_z = 0.0 if asymptotic else math.sqrt(sum(counts.n_z) / 2.0 * log_term)
    dev_m = 0.0 if asymptotic else math.sqrt(sum(counts.m_z) / 2.0 * log_term)
    s_x0, s_x1 = _vacuum_and_single(counts.n_x, levels, p, dev_x)
    _, s_z1 = _vacuum_and_single(counts.n_z, levels, p, dev_z)
    m_hi, m_lo = _bounded(counts.m_z, levels, p, dev_m, +1), _bounded(counts.m_z, levels, p, dev_m, -1)
    v_z1 = max(0.0, _tau(levels, p, 1) * (m_hi[1] - m_lo[2]) / (mu2 - mu3))
    if s_z1 > 0.0 and s_x1 > 0.0:
        ratio = min(0.5, v_z1 / s_z1)
        phase = ratio if asymptotic else ratio + gamma(params.eps_sec, ratio, s_z1, s_x1)
    else:
        phase = 0.5
    bits = s_x0 + s_x1 * (1.0 - binary_entropy(min(phase, 0.5))) - leaked_ec
    if asymptotic:
        return FiniteKeyResult(counts, s_x0, s_x1, s_z1, v_z1, phase, leaked_ec, bits, 0, max(0.0, bits))
    bits -= 6.0 * math.log2(TERMS / params.eps_sec) + math.log2(2.0 / params.eps_cor)
    length = max(0, math.floor(bits)) if math.isfinite(bits) else 0
    return FiniteKeyResult(counts, s_x0, s_x1, s_z1, v_z1, phase, leaked_ec, bits, length, length / counts.pulses)


def shannon_leakage(counts: Counts, ec_efficiency: float) -> float:
    """lambda_EC = f_EC n_X h(E_X) (bits): the leakage model of Lim et al. Sec. IV."""
    return ec_efficiency * counts.key_bits * binary_entropy(counts.qber_x) if counts.key_bits else 0.0


@dataclass(frozen=True)
class FiniteKeyRate:
    """The finite-key rate of a link at one block size.

    Attributes
    ----------
    params : FiniteKeyParameters
        The protocol parameters it was computed with.
    pulses : float
        N, pulses per block.
    result : FiniteKeyResult
    per_second : float
        Secret bits per second at the source clock (bit/s).
    block_time_s : float
        Time to fill one block at the source clock (s).
    """

    params: FiniteKeyParameters
    pulses: float
    result: FiniteKeyResult
    per_second: float
    block_time_s: float


def block_time(pulses: float, clock_hz: float) -> float:
    """Time (s) the source takes to send ``pulses`` pulses at ``clock_hz`` pulses/s."""
    return pulses / clock_hz


def finite_key_rate(model: LinkModel, params: FiniteKeyParameters, pulses: float) -> FiniteKeyRate:
    """The key rate of blocks of ``pulses`` pulses (N) at the expected counts, lambda_EC = f_EC n_X h(E_X)."""
    counts = expected_counts(model, params, pulses)
    result = key_length(counts, params.levels(model), params, shannon_leakage(counts, model.ec_efficiency))
    return FiniteKeyRate(params, pulses, result, result.per_pulse * model.clock_hz, block_time(pulses, model.clock_hz))


def pulses_for_key_bits(model: LinkModel, params: FiniteKeyParameters, key_bits: float) -> float:
    """N (pulses) whose expected X-basis detections n_X are ``key_bits`` (a block size given in sifted bits)."""
    per_pulse = expected_counts(model, params, 1.0).key_bits
    return math.inf if per_pulse == 0.0 else key_bits / per_pulse


def lim_kappa_length(model: LinkModel, params: FiniteKeyParameters, pulses: float, kappa: float = 1e-15,
                     iterations: int = 30) -> FiniteKeyResult:
    """The key length with eps_sec = kappa l, as Lim et al. Sec. IV fix it (a fixed point in l).

    Starting from eps_sec = kappa N (N bounds any key length), each pass shortens l a little
    (a smaller eps_sec costs a larger log2(21/eps_sec)); the iteration settles in a few passes.
    """
    counts = expected_counts(model, params, pulses)
    leak = shannon_leakage(counts, model.ec_efficiency)
    length = pulses
    result = None
    for _ in range(iterations):
        eps = min(0.5, kappa * max(length, 1.0))
        result = key_length(counts, params.levels(model), replace(params, eps_sec=eps), leak)
        if result.length == length:
            break
        length = result.length
    if result is None:
        raise ValueError(f"iterations must be at least 1, got {iterations}")
    return result


@dataclass(frozen=True)
class Optimum:
    """Protocol parameters that maximise the finite-key rate, and the result there."""

    params: FiniteKeyParameters
    result: FiniteKeyResult


def _score(result: FiniteKeyResult) -> float:
    """What the search maximises: bits per pulse where a key exists; below that, a tiny multiple of the bound per
    key bit, so that the search climbs towards a key instead of towards N -> infinity (where bits / N -> 0-)."""
    if result.bits > 0.0:
        return result.bits / (1.0 if math.isinf(result.counts.pulses) else result.counts.pulses)
    return 1e-12 * result.bits / max(result.counts.key_bits, 1e-300)


#: starting points (q_X, p1, p2, p3, mu2 / mu1) of the search: key-heavy for large blocks, decoy-heavy for small ones
STARTS = ((0.9, 0.7, 0.2, 0.1, 0.3), (0.6, 0.4, 0.35, 0.25, 0.4), (0.3, 0.2, 0.4, 0.4, 0.2))


def optimise(model: LinkModel, evaluate, start: FiniteKeyParameters) -> Optimum:
    """The parameters (q_X, p1, p2, mu1, mu2) that maximise the key rate, mu3 and the epsilons of ``start`` kept.

    Parameters
    ----------
    model : LinkModel
    evaluate : callable
        ``evaluate(params) -> FiniteKeyResult`` (e.g. at a fixed N, or at a fixed n_X).
    start : FiniteKeyParameters
        Its mu1 and the :data:`STARTS` give the starting points.

    Nelder-Mead on unconstrained coordinates (logits of q_X, log-ratios of the intensity
    probabilities, mu1 = mu2 + mu3 + e^a, mu2 = mu3 + e^b) from each starting point.
    """
    mu1, _, mu3 = start.levels(model)

    def decode(x) -> FiniteKeyParameters:
        x = np.clip(x, -20.0, 20.0)
        w = np.exp(np.array([0.0, x[1], x[2]]) - max(0.0, x[1], x[2]))
        mu2 = mu3 + math.exp(min(x[4], 2.0))
        p1, p2, p3 = (float(v) for v in w / w.sum())
        return replace(start, intensities=Intensities(mu2 + mu3 + math.exp(min(x[3], 2.0)), mu2, mu3),
                       probabilities=(p1, p2, p3), basis_x=1.0 / (1.0 + math.exp(-x[0])))

    def objective(x) -> float:
        try:
            return -_score(evaluate(decode(x)))
        except (ValueError, OverflowError, ZeroDivisionError):
            return 1.0  # worse than any score (scores without key are ~1e-12)

    best = None
    for qx, p1, p2, p3, ratio in STARTS:
        mu2 = mu3 + ratio * (mu1 - mu3)
        x0 = np.array([math.log(qx / (1.0 - qx)), math.log(p2 / p1), math.log(p3 / p1),
                       math.log(max(mu1 - mu2 - mu3, 1e-3)), math.log(mu2 - mu3)])
        found = minimize(objective, x0, method="Nelder-Mead", options={"xatol": 1e-4, "fatol": 1e-16,
                                                                       "maxiter": 2000})
        if best is None or found.fun < best.fun:
            best = found
    assert best is not None  # STARTS is not empty
    params = decode(best.x)
    return Optimum(params, evaluate(params))
