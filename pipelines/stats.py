"""Statistics over seeds for the pipeline (docs/workflow.md, "Statistics over seeds"), in the
standard library only (the pipeline needs no scipy).

- `summary(values)`: n, mean, sample sd, and the 95 % confidence interval of the mean,
  mean ± t_{0.975, n−1} · sd / √n (Student's t: the seeds are independent draws of the packing,
  and with 3–10 of them the normal quantile 1.96 would be up to 6× too narrow).
- `t_quantile(p, dof)`: the Student-t quantile, by bisection on the CDF, which is the regularised
  incomplete beta function I_x(ν/2, 1/2) (Abramowitz & Stegun 26.7.1) evaluated with its continued
  fraction (Numerical Recipes 6.4, Lentz's method). Accurate to ~1e-10.
- `resamples(n, limit, rng)`: bootstrap resamples of n seeds (indices, drawn with replacement):
  every distinct multiset with its multinomial probability when there are at most `limit` of them
  (C(2n−1, n): 10 for 3 seeds, 126 for 5, 462 for 6), else `limit` Monte-Carlo draws of weight
  1/limit each.
- `weighted_quantile(values, weights, q)`: the smallest value whose cumulative weight reaches q
  (the percentile of the bootstrap distribution, exact or sampled).
"""
import itertools
import math


def _betacf(a, b, x):
    """Continued fraction of the incomplete beta function (Numerical Recipes 6.4)."""
    tiny, eps = 1e-300, 1e-15
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 500):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < eps:
            break
    return h


def incomplete_beta(a, b, x):
    """The regularised incomplete beta function I_x(a, b), 0 ≤ x ≤ 1."""
    if x <= 0:
        return 0.0
    if x >= 1:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1) / (a + b + 2):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def t_cdf(t, dof):
    """P(T ≤ t) for Student's t with `dof` degrees of freedom (A&S 26.7.1)."""
    tail = 0.5 * incomplete_beta(dof / 2.0, 0.5, dof / (dof + t * t))
    return 1.0 - tail if t >= 0 else tail


def t_quantile(p, dof):
    """The t with P(T ≤ t) = p, 0 < p < 1."""
    if not 0 < p < 1 or dof <= 0:
        raise ValueError(f"t_quantile: need 0 < p < 1 and dof > 0, got p = {p}, dof = {dof}")
    lo, hi = -1.0, 1.0
    while t_cdf(lo, dof) > p:
        lo *= 2
    while t_cdf(hi, dof) < p:
        hi *= 2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, dof) < p:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12 * max(1.0, abs(mid)):
            break
    return 0.5 * (lo + hi)


def summary(values):
    """{"n", "mean", "sd", "ci95", "values"} of the finite values (None entries are skipped: an
    undefined ratio). sd and ci95 are null below two values."""
    xs = [float(v) for v in values if v is not None and math.isfinite(v)]
    n = len(xs)
    out = {"n": n, "mean": math.fsum(xs) / n if n else None, "sd": None, "ci95": None,
           "values": [None if v is None else float(v) for v in values]}
    if n >= 2:
        mean = out["mean"]
        sd = math.sqrt(math.fsum((x - mean) ** 2 for x in xs) / (n - 1))
        half = t_quantile(0.975, n - 1) * sd / math.sqrt(n)
        out.update(sd=sd, ci95=[mean - half, mean + half])
    return out


def resamples(n, limit, rng):
    """[(indices, weight)]: the bootstrap resamples of n items (see the module doc)."""
    distinct = math.comb(2 * n - 1, n)
    if distinct <= limit:
        out = []
        for combo in itertools.combinations_with_replacement(range(n), n):
            counts = [combo.count(i) for i in range(n)]
            ways = math.factorial(n)
            for c in counts:
                ways //= math.factorial(c)
            out.append((list(combo), ways / n ** n))
        return out
    return [(sorted(rng.randrange(n) for _ in range(n)), 1.0 / limit) for _ in range(limit)]


def weighted_quantile(values, weights, q):
    """The smallest v with Σ weights of values ≤ v ≥ q · Σ weights."""
    pairs = sorted(zip(values, weights))
    total = math.fsum(weights)
    acc = 0.0
    for v, w in pairs:
        acc += w
        if acc >= q * total * (1 - 1e-12):
            return v
    return pairs[-1][0]
