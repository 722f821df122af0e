"""Ch. 8 figure: Fig. 8.11, the origami (Kresling) sleigh under tau = A sin(Omega t), A = 100,
Omega = 1, from rest in either well (alpha_e extended, alpha_c contracted), and the check of the
lead in issue 16: the text's (u_bar, omega1_bar) pairs are one-period means on the model's own
transient (at t ~ 1.3-1.4 ks from alpha_e and 1.85-1.9 ks from alpha_c), not on the limit cycle.

(a) the velocity limit cycles (u, omega1), settled, with the transient loop where the one-period
    means match the text; (b) the paths in the plane; (c) the segment length l(alpha(t)) of (8.15);
(d) one-period means of u and omega1 against the start of the period (sweep over the measurement
    start, each point its own simulation), with the text's values.
"""
import math

import matplotlib.pyplot as plt
import numpy as np

from common import fmt, run_csv, run_json, save, sweep, write_numbers

TEXT = {"e": (1.75e-2, 1.47e-2), "c": (4.15e-3, 7.94e-3)}  # (u_bar, omega1_bar), Sec. 8.2.4
FORCING = "periodic:A=100,Omega=1"
T = 2 * math.pi


def wells():
    """alpha_e, alpha_c: the rest equilibria of the segment (KINSOL from seeds near both wells)."""
    # u = 0.01: at rest the omega1 column of D f_z vanishes (no rotational damping), a singular
    # Newton step; a little speed makes it regular and Newton still lands on rest.
    r = run_json("equilibria", "kresling", "--seed", "alpha=0.5,u=0.01", "--seed", "alpha=1.9,u=0.01")
    alphas = sorted(e["state"]["alpha"] for e in r["equilibria"])
    return alphas[0], alphas[-1]


def length(alpha, n=8.0, p=7.0, mu_i=0.8, H=5.0):
    """l(alpha) of (8.15) with Fig. 8.11's geometry (models/include/sleigh/models/kresling.h)."""
    phi = math.pi / n
    R = p / (2 * math.sin(phi))
    alpha_c = 2 * mu_i * (math.pi / 2 - phi)
    return np.sqrt(H * H + 2 * R * R * (np.cos(alpha + 2 * phi) - np.cos(alpha_c + 2 * phi)))


def best_match(rows, alpha, text):
    """The measurement start whose one-period means are closest to the text's pair (max relative
    deviation of the two)."""
    best = None
    for r in rows:
        if abs(r["init.alpha"] - alpha) > 1e-9 or r["ok"] != 1.0:
            continue
        dev = max(abs(r["mean_u"] / text[0] - 1), abs(r["mean_omega1"] / text[1] - 1))
        if best is None or dev < best[0]:
            best = (dev, r["settle"], r["mean_u"], r["mean_omega1"])
    return best


def main():
    numbers = {}
    a_e, a_c = wells()
    numbers["8.11 wells alpha_e, alpha_c"] = (a_e, a_c)

    # settled means: one-period means after 8000 s (10 periods averaged)
    settled = sweep("ch8_settled", "kresling", "--torque", FORCING, "--axis", "init.alpha=%.12g,%.12g" % (a_e, a_c),
                    "--settle", 8000, "--settle-periods", 0, "--measure-periods", 10, "--mean", "u,omega1")
    # the transient: one-period means from every measurement start in [1000, 2500] s
    transient = sweep("ch8_transient", "kresling", "--torque", FORCING,
                      "--axis", "init.alpha=%.12g,%.12g" % (a_e, a_c), "--axis", "settle=1000:2500:151",
                      "--settle-periods", 0, "--measure-periods", 1, "--mean", "u,omega1")
    for tag, alpha in (("e", a_e), ("c", a_c)):
        s = [r for r in settled if abs(r["init.alpha"] - alpha) < 1e-9][0]
        numbers["8.11 alpha_%s settled u_bar, omega1_bar" % tag] = (s["mean_u"], s["mean_omega1"])
        numbers["8.11 alpha_%s settled vs text (relative)" % tag] = (
            s["mean_u"] / TEXT[tag][0] - 1, s["mean_omega1"] / TEXT[tag][1] - 1)
        _, t_coarse, _, _ = best_match(transient, alpha, TEXT[tag])
        # refine around the coarse grid's best start, 0.5 s apart
        fine = sweep("ch8_transient_fine_%s" % tag, "kresling", "--torque", FORCING,
                     "--axis", "init.alpha=%.12g" % alpha, "--axis", "settle=%g:%g:41" % (t_coarse - 10, t_coarse + 10),
                     "--settle-periods", 0, "--measure-periods", 1, "--mean", "u,omega1")
        dev, t, u, w = best_match(fine, alpha, TEXT[tag])
        numbers["8.11 alpha_%s transient best match: start t, u_bar, omega1_bar, max deviation" % tag] = (t, u, w, dev)
        # the window of starts where both means are within 0.5 % of the text
        close = [r["settle"] for r in fine + transient if abs(r["init.alpha"] - alpha) < 1e-9 and
                 max(abs(r["mean_u"] / TEXT[tag][0] - 1), abs(r["mean_omega1"] / TEXT[tag][1] - 1)) < 5e-3]
        numbers["8.11 alpha_%s starts with both within 0.5 %% of the text" % tag] = (min(close), max(close)) if close else None

    # trajectories for (a)-(c)
    runs = {}
    for tag, alpha in (("e", a_e), ("c", a_c)):
        runs[tag] = run_csv("simulate", "kresling", "--init", "alpha=%.12g" % alpha, "--torque", FORCING,
                            "--t-end", 8000, "--dt", 0.2)
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    colors = {"e": "b", "c": "k"}
    styles = {"e": "--", "c": "-"}
    # (a) velocity space, settled (t in [7900, 8000]) and the matching transient period
    a = axes[0][0]
    for tag, rows in runs.items():
        last = [r for r in rows if r["t"] >= 8000 - 2 * T]
        a.plot([r["u"] for r in last], [r["omega1"] for r in last], colors[tag] + styles[tag], lw=1.2,
               label="from alpha_%s, settled" % tag)
        t0 = numbers["8.11 alpha_%s transient best match: start t, u_bar, omega1_bar, max deviation" % tag][0]
        loop = [r for r in rows if t0 <= r["t"] <= t0 + T]
        a.plot([r["u"] for r in loop], [r["omega1"] for r in loop], colors[tag] + ":", lw=0.8,
               label="from alpha_%s, t = %.0f s" % (tag, t0))
    a.set_xlabel("u")
    a.set_ylabel(r"$\omega_1$")
    a.legend(fontsize=7)
    a.set_title("(a) limit cycles in (u, omega1)", fontsize=9)
    # (b) paths
    b = axes[0][1]
    for tag, rows in runs.items():
        part = [r for r in rows if r["t"] <= 2000]
        b.plot([r["x"] for r in part], [r["y"] for r in part], colors[tag] + styles[tag], lw=0.8,
               label="alpha_%s, t <= 2000 s" % tag)
    b.set_aspect("equal", "datalim")
    b.set_xlabel("x")
    b.set_ylabel("y")
    b.legend(fontsize=7)
    b.set_title("(b) paths of the plate", fontsize=9)
    # (c) segment length
    c = axes[1][0]
    for tag, rows in runs.items():
        part = [r for r in rows if r["t"] <= 60]
        c.plot([r["t"] for r in part], length(np.array([r["alpha"] for r in part])), colors[tag] + styles[tag],
               lw=1.0, label="alpha_%s" % tag)
    c.set_xlabel("t [s]")
    c.set_ylabel("l(alpha)")
    c.legend(fontsize=7)
    c.set_title("(c) length of the segment, (8.15)", fontsize=9)
    # (d) one-period means against the start of the period
    d = axes[1][1]
    for tag, alpha in (("e", a_e), ("c", a_c)):
        rows = sorted((r for r in transient if abs(r["init.alpha"] - alpha) < 1e-9), key=lambda r: r["settle"])
        d.plot([r["settle"] for r in rows], [r["mean_u"] / TEXT[tag][0] for r in rows], colors[tag] + "-", lw=1.0,
               label="u_bar / text, alpha_%s" % tag)
        d.plot([r["settle"] for r in rows], [r["mean_omega1"] / TEXT[tag][1] for r in rows], colors[tag] + ":",
               lw=1.0, label="omega1_bar / text, alpha_%s" % tag)
    d.axhline(1.0, color="r", lw=0.6)
    d.set_ylim(0.8, 1.3)
    d.set_xlabel("start of the period [s]")
    d.set_ylabel("one-period mean / text")
    d.legend(fontsize=7)
    me = numbers["8.11 alpha_e transient best match: start t, u_bar, omega1_bar, max deviation"]
    mc = numbers["8.11 alpha_c transient best match: start t, u_bar, omega1_bar, max deviation"]
    d.set_title("(d) the text's pairs on the transient: alpha_e at t = %.0f s (%.2f %%),\nalpha_c at t = %.0f s (%.2f %%)"
                % (me[0], 100 * me[3], mc[0], 100 * mc[3]), fontsize=9)
    se, sc = numbers["8.11 alpha_e settled u_bar, omega1_bar"], numbers["8.11 alpha_c settled u_bar, omega1_bar"]
    fig.suptitle("Fig. 8.11, A = 100, Omega = 1. Settled means, ours: alpha_e (%s, %s), alpha_c (%s, %s); text: "
                 "(1.75e-2, 1.47e-2), (4.15e-3, 7.94e-3)" % (fmt(se[0]), fmt(se[1]), fmt(sc[0]), fmt(sc[1])), fontsize=9)
    save(fig, "fig8_11.png")
    write_numbers("ch8", numbers)


if __name__ == "__main__":
    main()
