#!/usr/bin/env python3
"""Plots of `pmpc reproduce segway` from its CSV files (Debian's python3-matplotlib).

Usage: /usr/bin/python3 scripts/plot_segway.py OUT_DIR
Writes fig_4_2.png (predicted input, h_CLF and h_LLS along the horizon of the converged
open-loop solutions at x(0), N = 20), fig_4_3.png, fig_4_4.png (input, pitch, pitch rate, CLF condition over time at N = 30)
and fig_4_5.png (step size, constraint violation, first-order optimality per SQP iteration).
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def trajectories(out, name, title):
    groups = defaultdict(list)
    for row in read(f"{out}/{name}.csv"):
        groups[row["controller"]].append(row)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    panels = [("u", "input u [A]"), ("theta", "pitch theta [rad]"),
              ("clf_condition", "V_dot + alpha_3 (<= 0)"), ("theta_dot", "pitch rate [rad/s]")]
    for ax, (key, label) in zip(axes.flat, panels):
        for controller, rows in groups.items():
            ax.plot([float(r["t"]) for r in rows], [float(r[key]) for r in rows], label=controller)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(f"{out}/{name.split('_stabilize')[0].split('_forced')[0]}.png", dpi=110)
    plt.close(fig)


def grouped(path, key):
    groups = defaultdict(list)
    for row in read(path):
        groups[row[key]].append(row)
    return groups


def finish(fig, axes, xlabel, title, path):
    axes[0].legend(fontsize=7)
    axes[-1].set_xlabel(xlabel)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def initial_solutions(out):
    groups = grouped(f"{out}/fig_4_2_initial_solutions.csv", "formulation")
    fig, axes = plt.subplots(3, 1, figsize=(8, 10), sharex=True)
    # symlog: CLF-0's violations are orders of magnitude larger than the others' margins.
    panels = [("u", "input u_k [A]", "steps-post", None),
              ("h_clf", "h_CLF = V_dot + alpha_3 (4.15), <= 0", "steps-post", 0.1),
              ("h_lls", "h_LLS = V(x_k) - V(x_hat) e^(-gamma t_k) (4.16), <= 0", "default", 0.01)]
    for ax, (key, label, style, linthresh) in zip(axes, panels):
        if linthresh is not None:
            ax.set_yscale("symlog", linthresh=linthresh)
        for name, rows in groups.items():
            points = [(float(r["t"]), float(r[key])) for r in rows if r[key] != ""]
            ax.plot([p[0] for p in points], [p[1] for p in points], label=name,
                    drawstyle=style, marker=".")
        ax.axhline(0.0, color="k", linewidth=0.8)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(True, alpha=0.3)
    finish(fig, axes, "t_k = k dt [s]",
           "Fig. 4.2: converged CLF-NMPC solutions at x_hat = [0, pi/8, 0, 0], N = 20",
           f"{out}/fig_4_2.png")


def convergence(out):
    groups = grouped(f"{out}/fig_4_5_convergence.csv", "formulation")
    fig, axes = plt.subplots(3, 1, figsize=(8, 10), sharex=True)
    keys = [("step_norm", "||dw||_2"), ("constraint_violation_l1", "||c(w)||_1"),
            ("lagrangian_gradient_l1", "||grad L||_1")]
    for ax, (key, label) in zip(axes, keys):
        for name, rows in groups.items():
            values = [max(float(r[key]), 1e-16) for r in rows]
            ax.semilogy([int(r["iteration"]) for r in rows], values, label=name)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    finish(fig, axes, "SQP iteration", "Fig. 4.5: cold-started SQP, N = 30", f"{out}/fig_4_5.png")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_segway.py OUT_DIR")
    out = sys.argv[1]
    initial_solutions(out)
    trajectories(out, "fig_4_3_stabilize", "Fig. 4.3: x(0) = [0, pi/8, 0, 0] -> x_e, N = 30")
    trajectories(out, "fig_4_4_forced", "Fig. 4.4: x_e -> x_d = [0, pi/8, 0, 0], N = 30")
    convergence(out)


if __name__ == "__main__":
    main()
