"""robust.py - robust summaries of per-network ratios (standard library only).

The paired ratios themselves, their median and their mean of logs are views of the store
(schema/*_robust_ratios.sql: realization_ratio, ratio_summary); what SQL cannot do well, the
bootstrap interval of the median, is here. Deterministic: the same values, seed and number of
resamples give the same interval, bit for bit, on any machine (the resampling draws indices
from random.Random(seed).random() only, whose Mersenne Twister stream is fixed for an int
seed).
"""
import math
import random

BOOTSTRAP_RESAMPLES = 10000
BOOTSTRAP_SEED = 1


def median(values):
    """The middle value of values, or the mean of the two middle ones (as the view's)."""
    v = sorted(values)
    n = len(v)
    if n == 0:
        raise ValueError("median of no values")
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def bootstrap_median_interval(values, level=0.95, resamples=BOOTSTRAP_RESAMPLES,
                              seed=BOOTSTRAP_SEED):
    """Percentile bootstrap interval (lo, hi) of the median of values at the given level.

    Draws `resamples` samples of len(values) with replacement (index int(u * n), u from
    random.Random(seed).random()), takes each one's median, and returns the order statistics
    at floor(resamples * (1 - level) / 2) and ceil(resamples * (1 + level) / 2) - 1 of the
    sorted medians. The order of `values` matters for the bytes (the campaign tool passes them
    by realization index).
    """
    v = list(values)
    n = len(v)
    if n == 0:
        raise ValueError("bootstrap of no values")
    if not 0 < level < 1 or resamples < 1:
        raise ValueError("level must lie in (0, 1) and resamples be >= 1")
    rng = random.Random(seed)
    meds = sorted(median([v[int(rng.random() * n)] for _ in range(n)])
                  for _ in range(resamples))
    lo = int(math.floor(resamples * (1 - level) / 2))
    hi = int(math.ceil(resamples * (1 + level) / 2)) - 1
    return meds[lo], meds[min(hi, resamples - 1)]
