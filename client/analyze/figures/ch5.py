#!/usr/bin/env python3
"""Chapter 5 of the dissertation (the Chaplygin sleigh with a passive unbalanced rotor):
Poincare maps (Fig. 5.8 a, b), the four Lyapunov exponents at eps = 0.1, E = 0.1127 and their
convergence, the largest exponent against the energy (Fig. 5.9), return times (Fig. 5.11) and
power spectra (Figs. 5.12-5.13), computed with build/bin/sleigh-analyze and drawn as PNG with the
text's printed value beside ours. The numbers go to gallery/ch5_numbers.json; gallery/ch5.md
discusses them.

Run from the repository root (Debian's python3 with python3-matplotlib and python3-numpy):
    python3 client/analyze/figures/ch5.py            # the committed figures: ~40 min on one core
    python3 client/analyze/figures/ch5.py --quick    # short runs (minutes), for a check only

Setting ("interpretation A", see gallery/ch5.md): the model's defaults eps = 0.1, m = b = 1,
K^2 = 1 + eps, and Fig. 5.2's state u = 0, Omega = 0.1, omega = 1, delta = 0 with its velocities
scaled onto the text's energy E = 0.1127 (--energy; exact time rescaling for this purely kinetic
system). eps = 0.01 takes K^2 = 1 + eps likewise. "Interpretation B" keeps Fig. 5.2's state as
printed and raises K until that state has E = 0.1127.
"""
import argparse
import io
import json
import math
import os
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

E_TEXT = 0.1127
TEXT_EXPONENTS = [2.9e-4, 2.203e-4, -2.2e-4, 2.02e-5]
DPI = 100


def eps_params(eps, k2=None):
    """The scaled parameter set: K^2 = 1 + eps unless given."""
    k2 = 1.0 + eps if k2 is None else k2
    return "eps=%r,K=%r" % (eps, math.sqrt(k2))


class Tool:
    def __init__(self, binary):
        self.binary = binary

    def run(self, *args, stdin=None):
        t0 = time.time()
        cmd = [self.binary] + [str(a) for a in args]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True, input=stdin).stdout
        print("  %5.0f s  %s" % (time.time() - t0, " ".join(cmd[1:])[:150]), file=sys.stderr)
        return out

    def table(self, *args, stdin=None):
        text = self.run(*args, stdin=stdin)
        return np.genfromtxt(io.StringIO(text), delimiter=",", names=True, comments="#")

    def json(self, *args):
        return json.loads(self.run(*args))


def psd_summary(text):
    for line in text.splitlines():
        if line.startswith("# "):
            return json.loads(line[2:])["summary"]
    return {}


_states = {}


def state_after_transient(tool, params, transient):
    """The full state at the first crossing of Sigma_2pi after the transient (E = 0.1127)."""
    if (params, transient) in _states:
        return _states[(params, transient)]
    row = tool.table("poincare", "passive_rotor", "--param", params, "--energy", E_TEXT,
                     "--section", "delta=0", "--period", "2pi", "--direction", "down",
                     "--transient", transient, "--t-end", transient + 100, "--max-points", 1)
    names = ["x", "y", "theta", "delta", "u", "Omega", "omega"]
    _states[(params, transient)] = (float(row["t"]),
                                    ",".join("%s=%.17g" % (n, float(row[n])) for n in names))
    return _states[(params, transient)]


def caption(fig, text):
    fig.text(0.01, 0.01, text, fontsize=7.5, va="bottom", ha="left", wrap=True)


def fig_5_8(tool, cfg, out, numbers):
    p = eps_params(0.1)
    common = ["--param", p, "--energy", E_TEXT, "--section", "delta=0", "--direction", "down",
              "--transient", cfg["transient"]]
    d = tool.table("poincare", "passive_rotor", *common, "--period", "2pi",
                   "--t-end", cfg["transient"] + cfg["poincare_2pi"])
    rt = d["return_time"]
    distinct = len(np.unique(np.round(rt / 1e-7)))
    width = float(rt.max() - rt.min())
    numbers["fig5_8a"] = {"points": int(len(d)), "u": [float(d["u"].min()), float(d["u"].max())],
                          "Omega": [float(d["Omega"].min()), float(d["Omega"].max())],
                          "omega": [float(d["omega"].min()), float(d["omega"].max())]}
    numbers["fig5_11a"] = {"iterations": int(len(rt)), "min": float(rt.min()),
                           "max": float(rt.max()), "mean": float(rt.mean()),
                           "distinct_at_1e-7": distinct,
                           "expected_coincidences_if_spread": float(len(rt) ** 2 * 1e-7 / (2 * width))}
    fig = plt.figure(figsize=(9, 4.6))
    ax = fig.add_subplot(121, projection="3d")
    ax.scatter(d["u"], d["Omega"], d["omega"], s=0.3, c="C0", depthshade=False)
    ax.set_xlabel("u [m/s]")
    ax.set_ylabel(r"$\Omega$ [rad/s]")
    ax.set_zlabel(r"$\omega$ [rad/s]")
    ax.set_title(r"$P_{2\pi}$: %d iterations" % len(d), fontsize=9)
    ax2 = fig.add_subplot(122)
    ax2.plot(d["u"], d["Omega"], ",", color="C0")
    ax2.set_xlabel("u [m/s]")
    ax2.set_ylabel(r"$\Omega$ [rad/s]")
    ax2.set_title(r"projection on ($u$, $\Omega$)", fontsize=9)
    fig.suptitle(r"Fig. 5.8 (a): Poincare map $P_{2\pi}$, $\delta = 2n\pi$, $\epsilon$ = 0.1, "
                 r"E = 0.1127", fontsize=10)
    caption(fig, "Text: 'not periodic for thousands of iterations and fills out a closed curve'. "
                 "Ours: %d iterations after a %.0f s transient fill a closed curve (a thin band), "
                 "u in [%.3f, %.3f], Omega in [%.3f, %.3f], omega in [%.2f, %.2f]."
            % (len(d), cfg["transient"], d["u"].min(), d["u"].max(), d["Omega"].min(),
               d["Omega"].max(), d["omega"].min(), d["omega"].max()))
    fig.subplots_adjust(bottom=0.16)
    fig.savefig(os.path.join(out, "fig5_8a_poincare_2pi.png"), dpi=DPI)
    plt.close(fig)

    q = tool.table("poincare", "passive_rotor", *common, "--period", "pi/2",
                   "--t-end", cfg["transient"] + cfg["poincare_quarter"])
    t0, init = state_after_transient(tool, p, cfg["transient"])
    a = tool.table("simulate", "passive_rotor", "--param", p, "--init", init,
                   "--t-end", cfg["attractor"], "--dt", 0.1)
    sheet = np.mod(np.round(q["delta"] / (math.pi / 2)), 4).astype(int)
    numbers["fig5_8b"] = {"points": int(len(q)),
                          "per_sheet": [int((sheet == k).sum()) for k in range(4)]}
    fig = plt.figure(figsize=(6.4, 5.4))
    ax = fig.add_subplot(111, projection="3d")
    ax.scatter(a["u"], a["Omega"], a["omega"], s=0.05, c="0.6", depthshade=False,
               label="attractor (flow, dt = 0.1 s)")
    labels = ["0", r"$\pi/2$", r"$\pi$", r"$3\pi/2$"]
    for k in range(4):
        m = sheet == k
        ax.scatter(q["u"][m], q["Omega"][m], q["omega"][m], s=2, c="C%d" % k, depthshade=False,
                   label=r"$\delta$ = %s (mod $2\pi$)" % labels[k])
    ax.set_xlabel("u [m/s]")
    ax.set_ylabel(r"$\Omega$ [rad/s]")
    ax.set_zlabel(r"$\omega$ [rad/s]")
    ax.legend(fontsize=7, loc="upper left")
    fig.suptitle(r"Fig. 5.8 (b): Poincare map $P_{\pi/2}$, $\epsilon$ = 0.1, E = 0.1127",
                 fontsize=10)
    caption(fig, "Text: the iterations of P_pi/2 form four distinct closed loops on the attractor. "
                 "Ours: %d iterations, four closed loops (%s per sheet) on the flow's attractor."
            % (len(q), "/".join(str(n) for n in numbers["fig5_8b"]["per_sheet"])))
    fig.subplots_adjust(bottom=0.1)
    fig.savefig(os.path.join(out, "fig5_8b_poincare_quarter.png"), dpi=DPI)
    plt.close(fig)
    return d


def lyapunov(tool, params, energy_args, transient, duration, qr, record=None, extra=()):
    args = ["lyapunov", "passive_rotor", "--param", params, *energy_args,
            "--transient", transient, "--duration", duration, "--qr-interval", qr, *extra]
    if record:
        args += ["--record", record]
    return tool.json(*args)


def k2_for_fig_5_2_energy():
    """Interpretation B: K^2 with which Fig. 5.2's state (u = 0, Omega = 0.1, omega = 1,
    delta = 0) has E = 0.1127 under our reading of K (eps = 0.1, m = b = 1):
    E = 1/2 (I_c + m b^2) Omega^2 + 1/2 (I_r + m_r a^2) omega^2 + m_r a b Omega omega, with
    I_c = (K^2 - 1) m b^2 and I_r = (K^2 - 1 + eps) m_r a^2, is linear in k = K^2 - 1."""
    eps, Om, om = 0.1, 0.1, 1.0
    m_r, a = eps, eps

    def energy(k):
        return (0.5 * (k + 1.0) * Om ** 2 + 0.5 * ((k + eps) * m_r * a * a + m_r * a * a) * om ** 2
                + m_r * a * Om * om)
    k = (E_TEXT - energy(0.0)) / (energy(1.0) - energy(0.0))
    return 1.0 + k


def fig_lyapunov(tool, cfg, out, numbers):
    p = eps_params(0.1)
    energy = ["--energy", E_TEXT]
    text_setting = lyapunov(tool, p, energy, 1e4, 4000, cfg["text_qr"])
    long = lyapunov(tool, p, energy, 1e4, cfg["long"], 2.0, record=cfg["long"] / 200)
    k2b = k2_for_fig_5_2_energy()
    pb = eps_params(0.1, k2b)
    b_text = lyapunov(tool, pb, [], 1e4, 4000, cfg["text_qr"])
    b_long = lyapunov(tool, pb, [], 1e4, cfg["long_b"], 2.0, record=cfg["long_b"] / 200)
    numbers["lyapunov"] = {
        "text": TEXT_EXPONENTS,
        "A_text_setting": {k: text_setting[k] for k in ("exponents", "sum", "mean_divergence",
                                                        "time", "settings")},
        "A_long": {k: long[k] for k in ("exponents", "sum", "mean_divergence", "time")},
        "A_long_lambda1_times_t": [[r["t"], r["exponents"][0] * r["t"]]
                                   for r in long["convergence"][::20]],
        "B_K2": k2b,
        "B_energy": b_text["energy"],
        "B_text_setting": {k: b_text[k] for k in ("exponents", "sum", "mean_divergence")},
        "B_long": {k: b_long[k] for k in ("exponents", "sum", "mean_divergence", "time")},
    }
    t = np.array([r["t"] for r in long["convergence"]])
    lam = np.array([r["exponents"] for r in long["convergence"]])
    tb = np.array([r["t"] for r in b_long["convergence"]])
    lamb = np.array([r["exponents"] for r in b_long["convergence"]])
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4.4))
    for j in range(4):
        ax.loglog(t, np.abs(lam[:, j]), color="C%d" % j, label=r"$|\lambda_%d|$, A" % (j + 1))
        ax.loglog(tb, np.abs(lamb[:, j]), color="C%d" % j, ls=":", lw=1)
    ax.loglog(t, 1.0 / t, "k--", lw=0.8, label="1/T")
    for j, v in enumerate(TEXT_EXPONENTS):
        ax.plot([4000], [abs(v)], "o", mfc="none", color="C%d" % j, ms=6)
    ax.axvline(4000, color="0.7", lw=0.8)
    ax.set_xlabel("averaging time T [s] (after a 1e4 s transient)")
    ax.set_ylabel(r"running estimate $|\lambda_j(T)|$ [1/s]")
    ax.legend(fontsize=7, ncol=2)
    ax.set_title("solid: A (our setting), dotted: B (K from E); circles: the text at T = 4000 s",
                 fontsize=8)
    ax2.plot(t, lam[:, 0] * t, label=r"$\lambda_1 T$, A")
    ax2.plot(t, -lam[:, 3] * t, label=r"$-\lambda_4 T$, A")
    ax2.plot(tb, lamb[:, 0] * tb, ":", label=r"$\lambda_1 T$, B")
    ax2.set_xlabel("T [s]")
    ax2.set_ylabel(r"log stretching $\lambda_1 T$")
    ax2.legend(fontsize=8)
    ax2.set_title("a positive exponent grows linearly here; ours saturates", fontsize=8)
    ex = text_setting["exponents"]
    fig.suptitle(r"Ch. 5 Lyapunov spectrum, $\epsilon$ = 0.1, E = 0.1127 (Benettin, QR every "
                 r"$\Delta t$)", fontsize=10)
    caption(fig, "Text (T = 4000 s): 2.9e-4, 2.203e-4, -2.2e-4, 2.02e-5. Ours, same settings: "
                 "%s; sum %.2e = mean divergence %.2e. Ours at T = %.0f s: %s; lambda_1 T "
                 "saturates at %.0f: the largest exponent tends to 0 as 1/T."
            % (", ".join("%.3g" % v for v in ex), text_setting["sum"],
               text_setting["mean_divergence"], long["time"],
               ", ".join("%.2g" % v for v in long["exponents"]), lam[-1, 0] * t[-1]))
    fig.subplots_adjust(bottom=0.2, wspace=0.3)
    fig.savefig(os.path.join(out, "ch5_lyapunov_convergence.png"), dpi=DPI)
    plt.close(fig)


def fig_5_9(tool, cfg, out, numbers):
    p = eps_params(0.1)
    energies = [1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0, 1e3]
    rows = []
    for E in energies:
        s = math.sqrt(E_TEXT / E)  # time scale relative to E = 0.1127
        r = lyapunov(tool, p, ["--energy", E], 1e4 * s, cfg["fig5_9"] * s, 1.0 * s,
                     extra=["--count", 1])
        rows.append({"E": E, "lambda1": r["exponents"][0], "T": r["time"],
                     "lambda1_T": r["exponents"][0] * r["time"]})
    numbers["fig5_9"] = {"rows": rows, "text_min": 1.1e-4,
                         "note": "T = %g s sqrt(0.1127 / E) at every E" % cfg["fig5_9"]}
    E = np.array([r["E"] for r in rows])
    lam = np.array([r["lambda1"] for r in rows])
    ref = lam[2] * np.sqrt(E / E[2])
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    ax.loglog(E, lam, "o-", label=r"ours: $\lambda_1$, T = %g s $\sqrt{0.1127/E}$" % cfg["fig5_9"])
    ax.loglog(E, ref, "k--", lw=0.8, label=r"exact scaling $\lambda_1 \propto \sqrt{E}$")
    ax.loglog(E, 125.0 / np.array([r["T"] for r in rows]), ":", color="C3",
              label=r"125 / T (the saturated $\lambda_1 T$ of the long run)")
    ax.plot([1e-3], [1.1e-4], "s", mfc="none", color="C1", ms=8,
            label="text: smallest value 1.1e-4 (at E = 1e-3)")
    ax.set_xlabel("E [J]")
    ax.set_ylabel(r"$\lambda_1$ [1/s]")
    ax.legend(fontsize=7)
    fig.suptitle(r"Fig. 5.9: largest Lyapunov exponent against the energy, $\epsilon$ = 0.1",
                 fontsize=10)
    caption(fig, "Text: positive from E = 1e-3 to 1e3, smallest about 1.1e-4. Ours: %.2e at "
                 "E = 1e-3 to %.2e at E = 1e3 over the same number of rotor turns at every E (the "
                 "flow at E is the flow at E0 run sqrt(E/E0) times faster, so lambda scales as "
                 "sqrt(E)); each is a finite-time value, lambda_1 T = %.0f-%.0f, of a stretching "
                 "that saturates (convergence figure): the limit is 0 at every E."
            % (lam[0], lam[-1], min(r["lambda1_T"] for r in rows),
               max(r["lambda1_T"] for r in rows)))
    fig.subplots_adjust(bottom=0.2)
    fig.savefig(os.path.join(out, "fig5_9_lyapunov_energy.png"), dpi=DPI)
    plt.close(fig)


def fig_5_11(tool, cfg, out, numbers, p2pi):
    p = eps_params(0.01)
    d = tool.table("poincare", "passive_rotor", "--param", p, "--energy", E_TEXT,
                   "--section", "delta=0", "--period", "2pi", "--direction", "down",
                   "--transient", cfg["transient"], "--t-end", cfg["transient"] + cfg["return_b"])
    rt = d["return_time"]
    numbers["fig5_11b"] = {"iterations": int(len(rt)), "min": float(rt.min()),
                           "max": float(rt.max()), "first": float(rt[0]), "last": float(rt[-1]),
                           "omega_first": float(d["omega"][0]), "omega_last": float(d["omega"][-1]),
                           "distinct_at_1e-7": int(len(np.unique(np.round(rt / 1e-7))))}
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax.plot(np.arange(len(p2pi)), p2pi["return_time"], ",", color="C0")
    ax.set_title(r"(a) $\epsilon$ = 0.1", fontsize=9)
    ax2.plot(np.arange(len(d)), rt, ",", color="C1")
    ax2.set_title(r"(b) $\epsilon$ = 0.01", fontsize=9)
    for a in (ax, ax2):
        a.set_xlabel("iteration n")
        a.set_ylabel(r"return time $t_n$ [s]")
    a11 = numbers["fig5_11a"]
    fig.suptitle(r"Fig. 5.11: return times of $P_{2\pi}$, E = 0.1127", fontsize=10)
    caption(fig, "Text: bounded in an interval, no two equal to 1e-7. Ours (a): %d returns in "
                 "[%.4f, %.4f] s, %d distinct at 1e-7; (b): after the text's 1e4 s transient the "
                 "eps = 0.01 sleigh is still in its second transient (omega %.2f -> %.2f rad/s), "
                 "so the return times drift from %.4f to %.4f s."
            % (a11["iterations"], a11["min"], a11["max"], a11["distinct_at_1e-7"],
               numbers["fig5_11b"]["omega_first"], numbers["fig5_11b"]["omega_last"],
               numbers["fig5_11b"]["first"], numbers["fig5_11b"]["last"]))
    fig.subplots_adjust(bottom=0.22, wspace=0.3)
    fig.savefig(os.path.join(out, "fig5_11_return_times.png"), dpi=DPI)
    plt.close(fig)


def band(f, S, f_min):
    """The frequency interval above f_min holding the central 90 % of that part's power."""
    m = f > f_min
    c = np.cumsum(S[m])
    c /= c[-1]
    return float(f[m][np.searchsorted(c, 0.05)]), float(f[m][np.searchsorted(c, 0.95)])


def fig_psd(tool, cfg, out, numbers, eps, name, text_band, fmax):
    p = eps_params(eps)
    t0, init = state_after_transient(tool, p, cfg["transient"])
    sim = tool.run("simulate", "passive_rotor", "--param", p, "--init", init,
                   "--t-end", cfg["psd_record"], "--dt", cfg["psd_dt"])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    result = {}
    for ax, column, label in zip(axes, ["u", "Omega"], ["u", r"\Omega"]):
        text = tool.run("psd", "--column", column, "--segment", cfg["psd_segment"], stdin=sim)
        s = np.genfromtxt(io.StringIO(text), delimiter=",", names=True, comments="#")
        summary = psd_summary(text)
        lo, hi = band(s["f"], s["psd"], 0.3)
        fast = s["f"] > 0.3
        peak = float(s["f"][fast][np.argmax(s["psd"][fast])])
        result[column] = {"band_90": [lo, hi], "peak": peak, "df": summary["df"],
                          "segments": summary["segments"], "integral": summary["integral"],
                          "variance": summary["variance"]}
        ax.semilogy(s["f"], s["psd"], lw=0.5)
        ax.axvspan(text_band[0], text_band[1], color="C1", alpha=0.25, label="text's band")
        ax.axvspan(lo, hi, color="C2", alpha=0.2, label="ours: 90 % of the power above 0.3 Hz")
        ax.set_xlim(0, fmax)
        ax.set_xlabel("f [Hz]")
        ax.set_ylabel(r"$S_{%s}(f)$" % label)
        ax.legend(fontsize=7)
    numbers[name] = {"eps": eps, "t_start": t0, "text_band": text_band, **result}
    title = name.replace("fig", "Fig. ").replace("_", ".")
    fig.suptitle(r"%s: power spectral density of u and $\Omega$, $\epsilon$ = %g, E = 0.1127 "
                 r"(Welch, Hann, %d-sample segments)" % (title, eps, cfg["psd_segment"]),
                 fontsize=9)
    caption(fig, "Text: a broadband cluster at f in [%.2f, %.2f] Hz and distinct peaks near 0. "
                 "Ours (%g s from t = %.0f s): the cluster holds 90 %% of u's power above 0.3 Hz "
                 "in [%.2f, %.2f] Hz (its peak %.3f Hz), of Omega's in [%.2f, %.2f] Hz. Integral of "
                 "S_u = %.3e, variance %.3e (Parseval)."
            % (text_band[0], text_band[1], cfg["psd_record"], t0, result["u"]["band_90"][0],
               result["u"]["band_90"][1], result["u"]["peak"], result["Omega"]["band_90"][0],
               result["Omega"]["band_90"][1], result["u"]["integral"], result["u"]["variance"]))
    fig.subplots_adjust(bottom=0.22, wspace=0.3)
    fig.savefig(os.path.join(out, "%s_psd_eps%g.png" % (name, eps)), dpi=DPI)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default="build/bin/sleigh-analyze")
    ap.add_argument("--out", default="client/analyze/figures/gallery")
    ap.add_argument("--quick", action="store_true", help="short runs, not the committed figures")
    args = ap.parse_args()
    full = {"transient": 1e4, "poincare_2pi": 2e4, "poincare_quarter": 5000, "attractor": 2000,
            "text_qr": 0.01, "long": 4e5, "long_b": 1e5, "fig5_9": 4e4, "return_b": 5000,
            "psd_record": 5000, "psd_dt": 0.02, "psd_segment": 65536}
    quick = dict(full, poincare_2pi=2000, poincare_quarter=1000, attractor=500, text_qr=1.0,
                 long=2e4, long_b=1e4, fig5_9=4000, return_b=1000, psd_record=1000,
                 psd_segment=16384)
    cfg = quick if args.quick else full
    os.makedirs(args.out, exist_ok=True)
    tool = Tool(args.bin)
    numbers = {"settings": dict(cfg, quick=args.quick), "E": E_TEXT,
               "params_eps_0.1": eps_params(0.1), "params_eps_0.01": eps_params(0.01)}
    t0 = time.time()
    p2pi = fig_5_8(tool, cfg, args.out, numbers)
    fig_5_11(tool, cfg, args.out, numbers, p2pi)
    fig_psd(tool, cfg, args.out, numbers, 0.1, "fig5_12", [1.45, 1.8], 6.0)
    fig_psd(tool, cfg, args.out, numbers, 0.01, "fig5_13", [0.56, 0.6], 6.0)
    fig_lyapunov(tool, cfg, args.out, numbers)
    fig_5_9(tool, cfg, args.out, numbers)
    numbers["wall_seconds"] = round(time.time() - t0)
    with open(os.path.join(args.out, "ch5_numbers.json"), "w") as f:
        json.dump(numbers, f, indent=1)
    print("ch5: figures and ch5_numbers.json in %s (%.0f s)" % (args.out, time.time() - t0),
          file=sys.stderr)


if __name__ == "__main__":
    main()
