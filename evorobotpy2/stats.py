"""The project's statistics (the results page's, compare.py's and reproduce.py's), one way
throughout: every test two-sided, one value per replication, and beside every p an effect
size with its 95% interval.

- :func:`rank_sum`: two conditions' replications, Wilcoxon rank-sum (Mann-Whitney U)
  test; effect: the Hodges-Lehmann shift (median of the n₁n₂ differences) with Lehmann's
  distribution-free interval (order statistics of those differences, from the exact null
  distribution of U), and the probability of superiority U / (n₁n₂).
- :func:`signed_rank`: paired replications (by seed), Wilcoxon signed-rank test (zero
  differences dropped, Wilcoxon's method); effect: the median paired difference with the
  distribution-free interval of a median (order statistics from the binomial(n, ½)).
- :func:`share`: a proportion of replications, its Wilson interval, and a binomial test
  against ½ (does the behaviour occur in most replications?).
- :func:`two_shares`: two proportions, Fisher's exact test; effect: their difference with
  Newcombe's hybrid-score interval (from the two Wilson intervals).
- :func:`holm`: Holm's step-down adjustment of a family of p-values.

Each result carries ``statistic``, ``pvalue``, the effect and its :class:`Interval`, and
``smallest_p``: the smallest p the test can give at these n (a test whose smallest p is
not below α cannot support a claim whatever the data: the page calls it underpowered).
An interval that these n cannot give at 95% is ``(-inf, inf)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

LEVEL = 0.95


@dataclass(frozen=True)
class Interval:
    low: float
    high: float
    level: float  # the coverage it has (order-statistic intervals reach at least LEVEL)

    @property
    def bounded(self) -> bool:
        return math.isfinite(self.low) and math.isfinite(self.high)


UNBOUNDED = Interval(-math.inf, math.inf, 1.0)


@dataclass(frozen=True)
class RankSum:
    statistic: float  # U of the first sample
    pvalue: float
    n: tuple[int, int]
    shift: float  # Hodges-Lehmann: median of a_i - b_j
    interval: Interval  # of the shift
    superiority: float  # P(a > b) + ½ P(a = b)
    smallest_p: float
    exact_pvalue: float | None = None  # from the exact U distribution; None with ties

    def confidence_interval(self) -> Interval:
        return self.interval


@dataclass(frozen=True)
class SignedRank:
    statistic: float
    pvalue: float
    n: int  # pairs
    median_difference: float
    interval: Interval
    smallest_p: float
    w_plus: float = 0.0  # the signed ranks' sums: of the positive differences
    w_minus: float = 0.0  # and of the negative ones (zeros dropped, as the test does)

    def confidence_interval(self) -> Interval:
        return self.interval

    @property
    def leaning(self) -> float:
        """Which way the test leans: W+ − W−, and the median difference when they tie
        (positive: the first sample above)."""
        return self.w_plus - self.w_minus or self.median_difference


@dataclass(frozen=True)
class Share:
    k: int
    n: int
    pvalue: float  # binomial test against ½, two-sided
    interval: Interval  # Wilson
    smallest_p: float

    @property
    def proportion(self) -> float:
        return self.k / self.n

    def confidence_interval(self) -> Interval:
        return self.interval


@dataclass(frozen=True)
class TwoShares:
    first: Share
    second: Share
    pvalue: float  # Fisher's exact test, two-sided
    difference: float  # first - second
    interval: Interval  # Newcombe's hybrid score
    smallest_p: float

    def confidence_interval(self) -> Interval:
        return self.interval


# ---------------------------------------------------------------------- rank-sum
def u_null_counts(m: int, n: int) -> np.ndarray:
    """The number of arrangements of two samples of sizes ``m`` and ``n`` (no ties) whose
    U equals 0, 1, ..., mn: the exact null distribution of U, times C(m+n, m)."""
    # counts[j][u]: arrangements of i first-sample and j second-sample values, built up
    # by where the largest value comes from (the recursion of Mann and Whitney).
    previous = [np.ones(1, dtype=object) for _ in range(n + 1)]  # i = 0: U = 0 only
    for i in range(1, m + 1):
        row = [np.ones(1, dtype=object)]  # j = 0
        for j in range(1, n + 1):
            size = i * j + 1
            counts = np.zeros(size, dtype=object)
            # the largest is a first-sample value: it exceeds all j second-sample values
            counts[j : j + len(previous[j])] += previous[j]
            counts[: len(row[j - 1])] += row[j - 1]  # the largest is a second-sample value
            row.append(counts)
        previous = row
    return previous[n]


def _lehmann_rank(m: int, n: int, alpha: float) -> tuple[int, float]:
    """The largest k with P(U <= k - 1) <= alpha / 2 under no difference (0: none), and
    the coverage of the interval it gives, 1 - 2 P(U <= k - 1)."""
    if m * n <= 2500:
        cdf = (np.cumsum(u_null_counts(m, n)) / math.comb(m + n, m)).astype(float)
        k = int(np.searchsorted(cdf, alpha / 2, side="right"))
        return k, (1 - 2 * float(cdf[k - 1])) if k else 1.0
    from scipy.stats import norm

    mean, sd = m * n / 2, math.sqrt(m * n * (m + n + 1) / 12)
    return max(0, int(math.floor(mean - norm.ppf(1 - alpha / 2) * sd))), 1 - alpha


def rank_sum(a: Sequence[float], b: Sequence[float], level: float = LEVEL) -> RankSum:
    from scipy.stats import mannwhitneyu

    a, b = np.asarray(a, float), np.asarray(b, float)
    m, n = len(a), len(b)
    test = mannwhitneyu(a, b, alternative="two-sided")
    differences = np.sort((a[:, None] - b[None, :]).ravel())
    k, coverage = _lehmann_rank(m, n, 1 - level)
    if k >= 1:
        interval = Interval(float(differences[k - 1]), float(differences[m * n - k]), coverage)
    else:
        interval = UNBOUNDED
    return RankSum(
        float(test.statistic),
        float(test.pvalue),
        (m, n),
        float(np.median(differences)),
        interval,
        float(test.statistic) / (m * n),
        smallest_rank_sum_p(m, n),
        _exact_rank_sum_p(a, b),
    )


def _exact_rank_sum_p(a: np.ndarray, b: np.ndarray) -> float | None:
    """The two-sided p of the exact U distribution, which holds only without ties (None
    then: the exact distribution of tied ranks is another)."""
    from scipy.stats import mannwhitneyu

    if len(np.unique(np.concatenate([a, b]))) < len(a) + len(b):
        return None
    return float(mannwhitneyu(a, b, alternative="two-sided", method="exact").pvalue)


def smallest_rank_sum_p(m: int, n: int) -> float:
    return min(1.0, 2.0 / math.comb(m + n, m))


# ---------------------------------------------------------------------- signed-rank
def _median_rank(n: int, alpha: float) -> int:
    """The largest k with P(B <= k - 1) <= alpha / 2, B ~ binomial(n, ½) (0: none)."""
    from scipy.stats import binom

    k = 0
    while k < n and binom.cdf(k, n, 0.5) <= alpha / 2:
        k += 1
    return k


def median_interval(values: Sequence[float], level: float = LEVEL) -> Interval:
    """The distribution-free interval of a median: order statistics k and n + 1 - k."""
    from scipy.stats import binom

    x = np.sort(np.asarray(values, float))
    k = _median_rank(len(x), 1 - level)
    if k < 1:
        return UNBOUNDED
    coverage = 1 - 2 * float(binom.cdf(k - 1, len(x), 0.5))
    return Interval(float(x[k - 1]), float(x[len(x) - k]), coverage)


def signed_rank(
    first: Sequence[float], second: Sequence[float], level: float = LEVEL
) -> SignedRank:
    """``first[i]`` paired with ``second[i]`` (the same seed)."""
    from scipy.stats import rankdata, wilcoxon

    d = np.asarray(first, float) - np.asarray(second, float)
    if len(d) == 0:
        raise ValueError("no pairs")
    nonzero = int(np.count_nonzero(d))
    if nonzero == 0:
        statistic, p = 0.0, 1.0
    else:
        test = wilcoxon(d, alternative="two-sided", zero_method="wilcox")
        statistic, p = float(test.statistic), float(test.pvalue)
    kept = d[d != 0]
    ranks = rankdata(np.abs(kept)) if len(kept) else np.zeros(0)
    return SignedRank(
        statistic,
        p,
        len(d),
        float(np.median(d)),
        median_interval(d, level),
        min(1.0, 2.0 / 2 ** max(nonzero, 1)) if nonzero else 1.0,
        float(ranks[kept > 0].sum()),
        float(ranks[kept < 0].sum()),
    )


# ---------------------------------------------------------------------- proportions
def wilson(k: int, n: int, level: float = LEVEL) -> Interval:
    from scipy.stats import norm

    if n == 0:
        return UNBOUNDED
    z = float(norm.ppf(1 - (1 - level) / 2))
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return Interval(max(0.0, centre - half), min(1.0, centre + half), level)


def share(k: int, n: int, level: float = LEVEL) -> Share:
    from scipy.stats import binomtest

    p = float(binomtest(k, n, 0.5).pvalue) if n else 1.0
    return Share(k, n, p, wilson(k, n, level), min(1.0, 2 * 0.5**n) if n else 1.0)


def two_shares(k1: int, n1: int, k2: int, n2: int, level: float = LEVEL) -> TwoShares:
    from scipy.stats import fisher_exact

    a, b = share(k1, n1, level), share(k2, n2, level)
    p = float(fisher_exact([[k1, n1 - k1], [k2, n2 - k2]]).pvalue)
    d = a.proportion - b.proportion
    low = d - math.sqrt(
        (a.proportion - a.interval.low) ** 2 + (b.interval.high - b.proportion) ** 2
    )
    high = d + math.sqrt(
        (a.interval.high - a.proportion) ** 2 + (b.proportion - b.interval.low) ** 2
    )
    most_extreme = float(fisher_exact([[n1, 0], [0, n2]]).pvalue)
    return TwoShares(a, b, p, d, Interval(low, high, level), most_extreme)


# ---------------------------------------------------------------------- families
def holm(pvalues: Sequence[float]) -> list[float]:
    """Holm's step-down adjusted p-values, in the order given (each at most 1, and never
    below the one of a smaller raw p)."""
    order = sorted(range(len(pvalues)), key=lambda i: pvalues[i])
    adjusted = [1.0] * len(pvalues)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(pvalues) - rank) * pvalues[i]))
        adjusted[i] = running
    return adjusted
