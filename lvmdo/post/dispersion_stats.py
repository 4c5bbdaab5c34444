"""Statistics of a Monte Carlo of an optimized vehicle (issue 24): the objective's distribution,
the flight performance reserve, its convergence with N, a global sensitivity, impact ellipses.

* **Moments**: mean, standard deviation, the mean's 95 % confidence interval (t distribution).
* **Flight performance reserve** R_p for a probability p: the payload (or final mass) the nominal
  must keep back so that a share p of the dispersed flights still reaches the orbit,
  R_p = J_nominal − J_(1−p), the empirical (1 − p) quantile; with its distribution-free 95 %
  interval from the binomial distribution of the order statistics, and beside it the Gaussian
  value J_nominal − (mean − z_p σ).
* **Global sensitivity**: the standardized regression coefficients of J on the deviations,
  SRC_i = b_i σ_i / σ_J of the least-squares J ≈ b_0 + Σ b_i δ_i; for a response this linear
  (R² near 1) SRC_i² is the first-order Sobol index of quantity i (Saltelli et al., Global
  Sensitivity Analysis, 2008, Sec 1.2.5), and the shares say which dispersion drives the reserve.
* **Impact ellipses**: the spent stage's impact points in a local east/north plane (km) about their
  mean; the ellipse at Mahalanobis distance k (k = 3: "3 σ") of their covariance, semi-axes
  k √λ_i along the eigenvectors.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import stats

from lvmdo.constants import R_EQUATOR


def moments(x) -> dict:
    x = np.asarray(x, float)
    n = len(x)
    mean = float(np.mean(x))
    std = float(np.std(x, ddof=1)) if n > 1 else 0.0
    half = float(stats.t.ppf(0.975, n - 1) * std / math.sqrt(n)) if n > 1 else math.nan
    return {"n": n, "mean": mean, "std": std, "mean_ci95": [mean - half, mean + half], "min": float(np.min(x)),
            "max": float(np.max(x))}


def quantile_ci(x, q: float, level: float = 0.95) -> tuple[float, float, float]:
    """The empirical q quantile of ``x`` and its distribution-free ``level`` interval: the order
    statistics x_(l), x_(u) with l, u from the Binomial(n, q) quantiles (NaN where n is too small)."""
    xs = np.sort(np.asarray(x, float))
    n = len(xs)
    value = float(np.quantile(xs, q, method="inverted_cdf"))
    a = (1.0 - level) / 2.0
    lo_k = int(stats.binom.ppf(a, n, q))  # x_(lo_k) with 1-based rank lo_k
    hi_k = int(stats.binom.ppf(1.0 - a, n, q)) + 1
    lo = float(xs[lo_k - 1]) if lo_k >= 1 else math.nan
    hi = float(xs[hi_k - 1]) if hi_k <= n else math.nan
    return value, lo, hi


def reserve(x, nominal: float, p: float) -> dict:
    """R_p = nominal − the (1 − p) quantile (module docstring), its interval, the Gaussian value."""
    q, lo, hi = quantile_ci(x, 1.0 - p)
    m = moments(x)
    z = float(stats.norm.ppf(p))
    return {"probability": p, "value": nominal - q, "ci95": [nominal - hi, nominal - lo],
            "gaussian": nominal - (m["mean"] - z * m["std"]), "quantile": q, "z": z,
            "enough_samples": bool(math.isfinite(lo) and math.isfinite(hi))}


def convergence(x, nominal: float, p: float, points: int = 12) -> list[dict]:
    """The mean and the reserve over the first N samples, N on ``points`` steps up to all of them."""
    x = np.asarray(x, float)
    out = []
    for n in sorted({int(v) for v in np.linspace(min(10, len(x)), len(x), points)}):
        if n < 2:
            continue
        out.append({"n": n, "mean": float(np.mean(x[:n])), "std": float(np.std(x[:n], ddof=1)),
                    "reserve": reserve(x[:n], nominal, p)["value"]})
    return out


def regression_sensitivity(deviations, y, names: list[str]) -> dict:
    """Standardized regression coefficients of ``y`` on the columns of ``deviations`` (module
    docstring): ``{"r2", "items": [{name, slope, src, share}]}``, largest share first."""
    X = np.asarray(deviations, float)
    y = np.asarray(y, float)
    n, d = X.shape
    if n <= d + 1:
        return {"r2": math.nan, "items": []}
    A = np.column_stack([np.ones(n), X])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    fit = A @ coef
    sy = float(np.std(y, ddof=1))
    r2 = 1.0 - float(np.sum((y - fit) ** 2) / np.sum((y - y.mean()) ** 2)) if sy > 0 else math.nan
    items = []
    for j, name in enumerate(names):
        src = float(coef[j + 1] * np.std(X[:, j], ddof=1) / sy) if sy > 0 else 0.0
        items.append({"name": name, "slope": float(coef[j + 1]), "src": src, "share": src * src})
    return {"r2": r2, "items": sorted(items, key=lambda i: -i["share"])}


def local_plane(lat_deg, lon_deg, lat0_deg: float, lon0_deg: float) -> np.ndarray:
    """(n, 2) east / north distances (km) of points from (lat0, lon0) on the equatorial sphere
    (the local tangent plane: a few hundred km about the mean, where the ellipses are drawn)."""
    lat, lon = np.radians(np.asarray(lat_deg, float)), np.radians(np.asarray(lon_deg, float))
    la0, lo0 = math.radians(lat0_deg), math.radians(lon0_deg)
    dlon = (lon - lo0 + np.pi) % (2 * np.pi) - np.pi
    east = R_EQUATOR * np.cos(la0) * dlon / 1e3
    north = R_EQUATOR * (lat - la0) / 1e3
    return np.column_stack([east, north])


def impact_ellipse(lat_deg, lon_deg, k: float = 3.0) -> dict | None:
    """The k-σ ellipse of impact points (module docstring): centre (lat, lon), semi-axes (km), the
    major axis's azimuth (deg from north), and the east/north covariance (km²)."""
    lat, lon = np.asarray(lat_deg, float), np.asarray(lon_deg, float)
    if len(lat) < 3:
        return None
    lat0 = float(np.mean(lat))
    lon0 = float(math.degrees(math.atan2(np.mean(np.sin(np.radians(lon))), np.mean(np.cos(np.radians(lon))))))
    xy = local_plane(lat, lon, lat0, lon0)
    cov = np.cov(xy.T)
    w, v = np.linalg.eigh(cov)
    w = np.clip(w, 0.0, None)
    major = v[:, 1]
    return {"lat": lat0, "lon": lon0, "k": k, "semi_major_km": float(k * math.sqrt(w[1])),
            "semi_minor_km": float(k * math.sqrt(w[0])),
            "azimuth_deg": float(math.degrees(math.atan2(major[0], major[1])) % 180.0),
            "cov_km2": cov.tolist(), "n": int(len(lat))}


def ellipse_points(ell: dict, m: int = 73) -> tuple[np.ndarray, np.ndarray]:
    """(lat, lon) in degrees of the outline of :func:`impact_ellipse`'s ellipse, for the map."""
    th = np.linspace(0.0, 2 * np.pi, m)
    az = math.radians(ell["azimuth_deg"])
    a, b = ell["semi_major_km"], ell["semi_minor_km"]
    e = a * np.cos(th) * math.sin(az) + b * np.sin(th) * math.cos(az)
    n = a * np.cos(th) * math.cos(az) - b * np.sin(th) * math.sin(az)
    lat = ell["lat"] + np.degrees(n * 1e3 / R_EQUATOR)
    lon = ell["lon"] + np.degrees(e * 1e3 / (R_EQUATOR * math.cos(math.radians(ell["lat"]))))
    return lat, lon
