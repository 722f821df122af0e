"""Ch. 7 figures: efficiency and speed maps over the forcing (A, Omega).

Fig. 7.4: the one-link sleigh (one_link), tau = A cos(Omega t), A up to 200, Omega up to 50:
    (a) the efficiency mu = 1/2 m v_net^2 / E_in, (b) v_net, (c) E_in per period, with the level
    set of E_in through the maximum of mu (the text's magenta line).
Fig. 7.5: the two-link sleigh (two_link, eps = 0.1, K = 10, c_u = c_omega = c_delta = 1) on a
    lower range of A, where the text sees only serpentine straight-line motion; once with the
    hinge at 2 eps (our model: the one-link's mass distribution at delta = 0, the chapter's
    premise) and once at 3 eps (the printed equations).
Each grid point is an independent simulation from rest (Fig. 7.2: initial conditions all zero)
by `sleigh-analyze sweep`, settled 30 s + 10 periods, measured over 4 periods.
"""
import math

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

from common import fmt, save, sweep, write_numbers

SETTLE = ["--settle", 30, "--settle-periods", 10, "--measure-periods", 4, "--torque", "periodic:phase=cos"]


def grid(rows, key):
    As = sorted({r["A"] for r in rows})
    Ws = sorted({r["Omega"] for r in rows})
    Z = np.full((len(As), len(Ws)), np.nan)
    for r in rows:
        if r["ok"] == 1.0:
            Z[As.index(r["A"]), Ws.index(r["Omega"])] = r[key]
    return np.array(As), np.array(Ws), Z


def level_set_spread(A, W, mu, E, level):
    """mu along the contour E_in = level: its relative spread (max-min)/mean, from the grid cells the
    contour crosses (mu interpolated linearly along each crossed edge)."""
    vals = []
    for i in range(len(A)):
        for j in range(len(W) - 1):
            e0, e1 = E[i, j] - level, E[i, j + 1] - level
            if np.isfinite(e0) and np.isfinite(e1) and e0 * e1 < 0:
                f = e0 / (e0 - e1)
                vals.append(mu[i, j] + f * (mu[i, j + 1] - mu[i, j]))
    vals = np.array([v for v in vals if np.isfinite(v)])
    return (vals.max() - vals.min()) / vals.mean() if len(vals) > 1 else float("nan"), len(vals)


def panels(A, W, rows_of_maps, name, suptitle):
    """rows_of_maps: [(mu, v, E, level, titles)] one row per reading of E_in."""
    fig, axes = plt.subplots(len(rows_of_maps), 3, figsize=(13, 3.6 * len(rows_of_maps)), squeeze=False)
    for row, (mu, v, E, level, titles) in zip(axes, rows_of_maps):
        for k, (a, Z, t) in enumerate(zip(row, (mu, v, E), titles)):
            norm = matplotlib.colors.LogNorm() if k == 2 else None
            m = a.pcolormesh(W, A, Z, shading="nearest", cmap="viridis", norm=norm)
            fig.colorbar(m, ax=a)
            if np.isfinite(level):
                a.contour(W, A, E, levels=[level], colors="m", linewidths=1.2)
            a.set_xlabel(r"$\Omega$")
            a.set_ylabel("A")
            a.set_title(t, fontsize=8)
    fig.suptitle(suptitle, fontsize=9)
    fig.tight_layout()
    save(fig, name)


def argmax(A, W, Z):
    i, j = np.unravel_index(np.nanargmax(Z), Z.shape)
    return A[i], W[j], Z[i, j]


def readings(A, W, mu, E, mu_pos, E_pos):
    """Three readings of the text's E_in, mu = 1/2 m v^2 / E_in with each: the net work per period
    (as the caption of Fig. 7.4 (c) says), the net work per unit time (the mean input power E_in / T)
    and the positive work per period (what a drive that cannot take energy back draws)."""
    T = 2 * np.pi / W[np.newaxis, :]
    return {"per period": (mu, E), "per unit time": (mu * T, E / T), "positive work per period": (mu_pos, E_pos)}


def summarize(key, A, W, mu, v, E, numbers):
    a_mu, w_mu, mu_max = argmax(A, W, mu)
    level = E[list(A).index(a_mu), list(W).index(w_mu)]
    spread, n = level_set_spread(A, W, mu, E, level)
    j = list(W).index(w_mu)
    numbers.update({
        key + ": max mu, at (A, Omega)": (mu_max, a_mu, w_mu),
        key + ": E_in level through max mu, (max-min)/mean of mu along it": (level, spread),
        key + ": at that Omega, A of max mu vs A of max |v_net|": (A[np.nanargmax(mu[:, j])], A[np.nanargmax(v[:, j])]),
    })
    return a_mu, w_mu, mu_max, level, spread


ONE_LINK = {}  # the one-link maps, for the comparison in fig_7_5


def fig_7_4(numbers):
    rows = sweep("ch7_one_link", "one_link", "--axis", "A=4:200:50", "--axis", "Omega=1:50:50", *SETTLE)
    A, W, mu = grid(rows, "mu")
    _, _, v = grid(rows, "v_net")
    _, _, E = grid(rows, "E_in")
    _, _, mu_pos = grid(rows, "mu_pos")
    _, _, E_pos = grid(rows, "E_pos")
    v = np.abs(v)  # the sign of the averaged motion is ill-defined on self-enclosing paths
    a_v, w_v, v_max = argmax(A, W, v)
    numbers["7.4 one-link: max |v_net|, at (A, Omega)"] = (v_max, a_v, w_v)
    # v_net falls at large A for low Omega (self-enclosing paths): the A of max v at Omega = 3
    j3 = list(W).index(3.0)
    numbers["7.4 one-link: at Omega = 3, A of max |v_net| (then it falls)"] = A[np.nanargmax(v[:, j3])]
    ONE_LINK.update(A=A, W=W, v=v, maps=readings(A, W, mu, E, mu_pos, E_pos))
    maps, words = [], []
    for reading, (m, e) in readings(A, W, mu, E, mu_pos, E_pos).items():
        a_mu, w_mu, mu_max, level, spread = summarize("7.4 one-link, E_in " + reading, A, W, m, v, e, numbers)
        # "mu is maximized at a lower amplitude than v_net": the columns (Omega) where it is
        lower = [W[j] for j in range(len(W)) if A[np.nanargmax(m[:, j])] < A[np.nanargmax(v[:, j])]]
        numbers["7.4 one-link, E_in " + reading + ": Omega where mu peaks at a lower A than |v_net| (count, range)"] = (
            len(lower), (min(lower), max(lower)) if lower else None)
        maps.append((m, v, e, level, [
            "mu (E_in %s): max %s at A = %g, Omega = %g" % (reading, fmt(mu_max), a_mu, w_mu),
            "|v_net|: max %s at A = %g, Omega = %g" % (fmt(v_max), a_v, w_v),
            "E_in %s; magenta: the level through max mu" % reading]))
        words.append("%s: max at (%g, %g), %.0f %% along the level" % (reading, a_mu, w_mu, 100 * spread))
    panels(A, W, maps, "fig7_4.png",
           "Fig. 7.4, one-link sleigh (tau = A cos Omega t). Text: mu peaks at a particular input, at a lower A than "
           "v_net; mu nearly constant on the magenta level set.\nOurs (mu's spread along it): E_in " + ";\nE_in ".join(words))


def fig_7_5(numbers):
    for hinge, tag in ((2, "corrected hinge 2 eps"), (3, "printed hinge 3 eps")):
        rows = sweep("ch7_two_link_h%d" % hinge, "two_link", "--param", "eps=0.1,K=10,hinge=%d" % hinge,
                     "--axis", "A=1:30:30", "--axis", "Omega=1:50:50", *SETTLE)
        A, W, mu = grid(rows, "mu")
        _, _, v = grid(rows, "v_net")
        _, _, E = grid(rows, "E_in")
        _, _, turn = grid(rows, "turn_rate")
        _, _, mu_pos = grid(rows, "mu_pos")
        _, _, E_pos = grid(rows, "E_pos")
        straight = np.isfinite(turn) & (np.abs(turn) < 1e-3)
        v = np.abs(v)

        def growth(Z, axis):
            """Fraction of grid steps along the axis (A: 0, Omega: 1) where Z grows, straight points."""
            d = np.diff(Z, axis=axis)
            ok = np.isfinite(d) & (straight[1:, :] & straight[:-1, :] if axis == 0 else straight[:, 1:] & straight[:, :-1])
            return float(np.mean(d[ok] > 0)) if ok.any() else float("nan")

        # v_net against Omega at the largest A on straight points: a line through 0? (Fig. 7.6's claim)
        i = len(A) - 1
        sel = straight[i, :] & np.isfinite(v[i, :])
        slope, icpt = np.polyfit(W[sel], v[i, sel], 1) if sel.sum() > 2 else (float("nan"), float("nan"))
        key = "7.5 two-link (%s)" % tag
        # Ch. 7's point: the two-link sleigh is faster and more efficient for the same input. On
        # the (A, Omega) both grids share, the fraction where it is, and the median ratios.
        one = ONE_LINK
        common = [(i, list(one["A"]).index(a)) for i, a in enumerate(A) if a in list(one["A"])]
        ii, jj = [c[0] for c in common], [c[1] for c in common]
        v_ratio = v[ii, :] / one["v"][jj, :]
        mu_ratio = readings(A, W, mu, E, mu_pos, E_pos)["per period"][0][ii, :] / one["maps"]["per period"][0][jj, :]
        numbers[key + ": vs one-link at the shared (A, Omega): fraction faster, median v ratio"] = (
            float(np.nanmean(v_ratio > 1)), float(np.nanmedian(v_ratio)))
        numbers[key + ": vs one-link: fraction more efficient (mu per period), median mu ratio"] = (
            float(np.nanmean(mu_ratio > 1)), float(np.nanmedian(mu_ratio)))
        numbers.update({
            key + ": straight-line points (fraction)": float(straight.mean()),
            key + ": |v_net| vs Omega at A=%g: slope, intercept" % A[i]: (slope, icpt),
        })
        maps, words = [], []
        for reading, (m, e) in readings(A, W, mu, E, mu_pos, E_pos).items():
            mS = np.where(straight, m, np.nan)
            a_mu, w_mu, mu_max, level, spread = summarize(key + ", E_in " + reading, A, W, mS, v, e, numbers)
            gW, gA = growth(mS, 1), growth(mS, 0)
            numbers[key + ", E_in " + reading + ": mu grows along Omega, along A (fraction of steps)"] = (gW, gA)
            maps.append((mS, np.where(straight, v, np.nan), np.where(straight, e, np.nan), level, [
                "mu (E_in %s): max %s at A = %g, Omega = %g" % (reading, fmt(mu_max), a_mu, w_mu),
                "|v_net|", "E_in %s" % reading]))
            words.append("%s: mu grows along Omega in %.0f %%, along A in %.0f %% of steps" % (reading, 100 * gW, 100 * gA))
        panels(A, W, maps, "fig7_5_h%d.png" % hinge,
               "Fig. 7.5, two-link sleigh, %s (eps = 0.1, K = 10; white: not straight on average, %.0f %% of points). "
               "Text: mu grows with Omega and A over a large range.\nOurs, E_in " % (tag, 100 * (1 - straight.mean()))
               + ";\nE_in ".join(words))


def main():
    numbers = {}
    fig_7_4(numbers)
    fig_7_5(numbers)
    write_numbers("ch7", numbers)


if __name__ == "__main__":
    main()
