"""Ch. 6 figures: the elastic rotor sleigh's fixed points and their bifurcations.

Fig. 6.2 (a)/(b): case 1 (k1 = 1, k2 = 0), the line u = sqrt(2 E / m): eigenvalues of D f_R
    against eps at E = 1, and the Hopf point's independence of E.
Fig. 6.2 (c): case 7 (k1 = -7, k2 = 1), the line in the spring's well, against eps at E = 1,
    under two readings of E = 1, and the text's printed well sqrt(-k2/k1) (not a fixed point).
Fig. 6.4 (a): case 9/10 circles at eps = 0.35 in the (u, omega1) plane as E varies: where they
    exist (the fold) and where xi_1 loses stability (the Hopf point).
All with K = l = m = 1 (scaled set (6.7)). Every eigenvalue comes from sleigh-analyze (AutoDiff
Jacobian, restricted to the energy level); continuation and bisection to 1e-6 in the parameter.
"""
import math

import matplotlib.pyplot as plt

from common import fmt, run_json, save, write_numbers

TEXT = {"case1_hopf": 0.707, "case7": (0.349, 0.351, 0.698), "fold_E": 4.7, "hopf_E": 208.1}


def continuation(params, vary, start, end, seed, energy=None, extra=()):
    args = ["continue", "elastic_rotor", "--param", params, "--vary", vary, "--from", start, "--to", end,
            "--seed", seed]
    if energy is not None:
        args += ["--energy", energy]
    return run_json(*args, *extra)


def events(branch, kind):
    return [e for e in branch["events"] if e["kind"] == kind]


def real_parts(branch):
    ps = [p["p"] for p in branch["points"]]
    k = len(branch["points"][0]["eigenvalues"])
    re = [[p["eigenvalues"][i][0] for p in branch["points"]] for i in range(k)]
    return ps, re


def fig_6_2ab(numbers):
    b = continuation("k1=1,k2=0", "eps", 0.02, 0.98, "u=%.12g" % math.sqrt(2.0), energy=1)
    hopf = events(b, "hopf")[0]
    numbers["6.2a hopf eps (E=1)"] = hopf["p"]
    spread = []
    for E in (1e-3, 1e-1, 1e1, 1e3, 1e6):
        bE = continuation("k1=1,k2=0", "eps", 0.5, 0.9, "u=%.12g" % math.sqrt(2.0 * E), energy=E)
        spread.append(events(bE, "hopf")[0]["p"])
    numbers["6.2a hopf eps spread over E=1e-3..1e6"] = max(spread) - min(spread)

    ps, re = real_parts(b)
    fig, (a, c) = plt.subplots(1, 2, figsize=(10, 3.8))
    # the three real parts: a complex pair (equal real parts) and a real eigenvalue
    for r in re:
        a.plot(ps, r, "k.", ms=2.5)
    a.axhline(0, color="k", lw=0.5)
    a.axvline(hopf["p"], color="r", ls="--", lw=0.8)
    a.set_ylim(-3, 1)
    a.set_xlabel(r"$\epsilon$")
    a.set_ylabel(r"Re $\lambda(Df_R)$")
    a.set_title("(a) case 1, E = 1: Hopf at eps = %.7f\n(text: 0.707; 1/sqrt(2) = %.7f)" % (hopf["p"], 1 / math.sqrt(2)),
                fontsize=9)
    # (b) the pair in the complex plane, labelled with eps
    pair = [(p["p"], p["eigenvalues"][0]) for p in b["points"] if abs(p["eigenvalues"][0][1]) > 1e-9]
    c.plot([z[0] for _, z in pair], [abs(z[1]) for _, z in pair], "b.-", ms=3)
    c.plot([z[0] for _, z in pair], [-abs(z[1]) for _, z in pair], "b.-", ms=3)
    shown = [(eps, z) for eps, z in pair if abs(z[1]) < 12]
    for eps, z in shown[:: max(1, len(shown) // 7)]:
        c.annotate("%.2f" % eps, (z[0], abs(z[1])), fontsize=7, xytext=(2, 4), textcoords="offset points")
    c.plot(hopf["eigenvalues"][0][0], abs(hopf["eigenvalues"][0][1]), "ro", ms=4)
    c.annotate("%.4f" % hopf["p"], (0, abs(hopf["eigenvalues"][0][1])), fontsize=7, color="r",
               xytext=(4, -10), textcoords="offset points")
    c.axvline(0, color="k", lw=0.5)
    c.set_xlim(-1.2, 0.3)
    c.set_ylim(-12, 12)
    c.set_xlabel(r"Re $\lambda$")
    c.set_ylabel(r"Im $\lambda$")
    c.set_title("(b) the pair crosses at eps_H; spread of eps_H over\nE = 1e-3 .. 1e6: %s (text: < 1e-4)"
                % fmt(numbers["6.2a hopf eps spread over E=1e-3..1e6"], 2), fontsize=9)
    save(fig, "fig6_2ab.png")


def fig_6_2c(numbers):
    d_e = math.sqrt(3.5)  # the minimum of k1 d^2 + k2 d^4 = sqrt(-k1 / (2 k2))
    V = -7.0 * d_e ** 2 + d_e ** 4
    readings = {
        "E = 1 total energy": 1.0,
        "E = 1 as in (6.5): u = sqrt(2E/m)": 1.0 + V,
    }
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    a = axes[0]
    styles = ["-", ":"]
    for (label, E), ls in zip(readings.items(), styles):
        u = math.sqrt(2.0 * (E - V))
        b = continuation("k1=-7,k2=1", "eps", 0.02, 0.98, "delta=%.12g,u=%.12g" % (d_e, u), energy=E)
        bp, hopf = events(b, "branch_point"), events(b, "hopf")
        numbers["6.2c %s: real eigenvalue crosses 0 at eps" % label] = bp[0]["p"] if bp else None
        numbers["6.2c %s: hopf eps" % label] = hopf[0]["p"] if hopf else None
        ps, re = real_parts(b)
        for i, r in enumerate(re):
            a.plot(ps, r, "k", ls="none", marker="." if ls == "-" else "x", ms=2.5,
                   label=label if i == 0 else None)
    for v in TEXT["case7"]:
        a.axvline(v, color="r", ls="--", lw=0.7)
    for key in ("6.2c E = 1 total energy: real eigenvalue crosses 0 at eps", "6.2c E = 1 total energy: hopf eps"):
        a.axvline(numbers[key], color="b", ls="-", lw=0.7)
    a.axhline(0, color="k", lw=0.5)
    a.set_ylim(-8, 3)
    a.set_xlabel(r"$\epsilon$")
    a.set_ylabel(r"Re $\lambda(Df_R)$")
    a.legend(fontsize=7, loc="lower left")
    a.set_title("(c) case 7 at delta = sqrt(7/2): ours (blue) %.4f, %.4f;\ntext (red) 0.349, 0.351, 0.698"
                % (numbers["6.2c E = 1 total energy: real eigenvalue crosses 0 at eps"],
                   numbers["6.2c E = 1 total energy: hopf eps"]), fontsize=9)

    # The text's printed well sqrt(-k2/k1) is no fixed point; D f_R there (its chart, u from E = 1):
    c = axes[1]
    eps_grid = [0.02 + 0.01 * i for i in range(97)]
    rows, saddle = [], 0
    for eps in eps_grid:
        r = run_json("equilibria", "elastic_rotor", "--param", "eps=%.4f,k1=-7,k2=1" % eps, "--energy", 1,
                     "--seed", "delta=%.12g" % math.sqrt(1.0 / 7.0), "--linearize")["equilibria"][0]
        rows.append([z[0] for z in r["eigenvalues"]])
        saddle += r["type"] == "saddle (1 unstable)"
    for i in range(3):
        c.plot(eps_grid, [r[i] for r in rows], "g")
    c.axhline(0, color="k", lw=0.5)
    c.set_ylim(-30, 30)
    c.set_xlabel(r"$\epsilon$")
    c.set_title("(c') at the printed well sqrt(-k2/k1) (not a fixed point):\nreal, one positive for %d of %d eps"
                % (saddle, len(eps_grid)), fontsize=9)
    numbers["6.2c printed well: saddle for eps grid points"] = "%d/%d" % (saddle, len(eps_grid))
    save(fig, "fig6_2c.png")


def stable_curve(branch):
    return any(p["stability"] == "stable" for p in branch["points"])


def fig_6_4a(numbers):
    """Circles (cases 9, 10) at eps = 0.35: found on E = 700 from a seed grid, then continued in E
    down through the fold and back up, the four symmetric curves each."""
    params = "eps=0.35,k1=-7,k2=1"
    found = run_json("equilibria", "elastic_rotor", "--param", params, "--energy", 700,
                     "--grid", "delta=-2.55,2.55", "--grid", "omega1=-70:70:15", "--grid", "u=-20:20:9")
    curves = {}
    for e in found["equilibria"]:
        if e["motion"]["kind"] != "circle":
            continue
        key = (e["state"]["delta"] > 0, e["state"]["omega1"] > 0)
        if key not in curves or abs(e["state"]["omega1"]) > abs(curves[key]["state"]["omega1"]):
            curves[key] = e  # xi_1 (the larger |omega1|) as the start
    fig, a = plt.subplots(figsize=(6.5, 5))
    folds, hopfs = [], []
    for key, e in sorted(curves.items()):
        s = e["state"]
        seed = "delta=%.12g,u=%.12g,omega1=%.12g" % (s["delta"], s["u"], s["omega1"])
        b = continuation(params, "E", 700, 20, seed, extra=("--step", 0.5, "--max-step", 10))
        folds += [ev["p"] for ev in events(b, "fold")]
        hopfs += [(ev["p"], ev["state"]) for ev in events(b, "hopf")]
        pts = b["points"]
        for i in range(len(pts) - 1):
            stable = pts[i]["stability"] == "stable" and pts[i + 1]["stability"] == "stable"
            a.plot([pts[i]["state"]["u"], pts[i + 1]["state"]["u"]],
                   [pts[i]["state"]["omega1"], pts[i + 1]["state"]["omega1"]],
                   "b-" if stable else "r:", lw=1.6 if stable else 1.2)
        for ev in events(b, "fold"):
            a.plot(ev["state"]["u"], ev["state"]["omega1"], "ko", ms=4)
            a.annotate("fold E=%.2f" % ev["p"], (ev["state"]["u"], ev["state"]["omega1"]), fontsize=7)
        for ev in events(b, "hopf"):
            a.plot(ev["state"]["u"], ev["state"]["omega1"], "ms", ms=5)
            a.annotate("Hopf E=%.1f" % ev["p"], (ev["state"]["u"], ev["state"]["omega1"]), fontsize=7)
        if stable_curve(b):  # xi_1 at the text's energies of interest, solved exactly there
            xi1 = pts[: next(i for i, p in enumerate(pts) if p["p"] < pts[i + 1]["p"]) + 1]
            for E in (100.0, TEXT["hopf_E"], 300.0):
                near = min(xi1, key=lambda p: abs(p["p"] - E))["state"]
                eq = run_json("equilibria", "elastic_rotor", "--param", params, "--energy", E, "--seed",
                              "delta=%.12g,u=%.12g,omega1=%.12g" % (near["delta"], near["u"], near["omega1"]))
                e = eq["equilibria"][0]
                a.plot(e["state"]["u"], e["state"]["omega1"], "g^", ms=4)
                a.annotate("E=%g: %s" % (E, e["type"]), (e["state"]["u"], e["state"]["omega1"]), fontsize=6,
                           xytext=(5, 0), textcoords="offset points")
                if e["state"]["omega1"] > 0:
                    numbers["6.4a xi_1 at E=%g: type, sigma" % E] = (e["type"], e["sigma"])
    numbers["6.4a circles exist above E (fold)"] = min(folds) if folds else None
    numbers["6.4a fold E over the four curves (spread)"] = (max(folds) - min(folds)) if folds else None
    numbers["6.4a hopf of xi_1 at E"] = min(p for p, _ in hopfs) if hopfs else None
    numbers["6.4a curves found from the seed grid"] = len(curves)
    a.set_xlabel("u*")
    a.set_ylabel(r"$\omega_1^*$")
    a.axhline(0, color="k", lw=0.4)
    a.axvline(0, color="k", lw=0.4)
    a.set_title("Fig. 6.4a: circles, eps = 0.35, E from the fold to 700 (solid: stable)\n"
                "ours: exist above E = %.2f, xi_1 Hopf at E = %.1f; text: 4.7 and 208.1"
                % (numbers["6.4a circles exist above E (fold)"], numbers["6.4a hopf of xi_1 at E"] or float("nan")),
                fontsize=9)
    save(fig, "fig6_4a.png")


def main():
    numbers = {}
    fig_6_2ab(numbers)
    fig_6_2c(numbers)
    fig_6_4a(numbers)
    write_numbers("ch6", numbers)


if __name__ == "__main__":
    main()
