#!/usr/bin/env python3
"""Plots a closed-loop run: scripts/plot_run.py DIR  ->  DIR/summary.png

Reads DIR/log.csv and DIR/metrics.json written by legged_nmpc_run (runner/closed_loop.h) and
draws four panels: base velocity in the heading frame vs the command, base height, a gait
diagram (planned contact per leg, with the simulator's measured contact underneath), and a
histogram of the MPC solve times. Needs Debian's python3-matplotlib (scripts/common.sh).
"""

import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless: write a file, never open a window
import matplotlib.pyplot as plt  # noqa: E402

LEGS = ["LF", "RF", "LH", "RH"]


def read_log(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"error: {path} has no rows")
    return rows


def column(rows, name):
    return [float(r[name]) for r in rows]


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print("usage: scripts/plot_run.py DIR", file=sys.stderr)
        return 2
    out_dir = argv[1]
    log_path = os.path.join(out_dir, "log.csv")
    metrics_path = os.path.join(out_dir, "metrics.json")
    for path in (log_path, metrics_path):
        if not os.path.exists(path):
            print(f"error: {path} not found (run legged_nmpc_run --out {out_dir} first)",
                  file=sys.stderr)
            return 2
    rows = read_log(log_path)
    with open(metrics_path) as f:
        metrics = json.load(f)
    t = column(rows, "t")

    fig, axes = plt.subplots(4, 1, figsize=(11, 13))
    title = os.path.basename(os.path.normpath(out_dir))
    status = f"FELL at {metrics['fall_time']:.2f} s" if metrics["fell"] else "no fall"
    fig.suptitle(f"{title}: {status}, {metrics['sim_time']:.1f} s simulated, "
                 f"{metrics['real_time_factor']:.2f}x real time")

    ax = axes[0]
    for name, cmd, label in (("vx_heading", "cmd_vx", "v_x"), ("vy_heading", "cmd_vy", "v_y"),
                             ("wz", "cmd_wz", "ω_z")):
        line, = ax.plot(t, column(rows, name), label=f"{label} measured", linewidth=0.8)
        ax.plot(t, column(rows, cmd), "--", color=line.get_color(), label=f"{label} command")
    ax.set_ylabel("heading frame (m/s, rad/s)")
    ax.legend(loc="upper left", ncol=3, fontsize=8)
    ax.grid(True, alpha=0.3)

    ax = axes[1]
    ax.plot(t, column(rows, "pz"), label="measured", linewidth=0.8)
    ax.plot(t, column(rows, "plan_pz"), "--", label="plan at t", linewidth=0.8)
    ax.axhline(0.35, color="r", linestyle=":", label="fall threshold")
    ax.set_ylabel("base height (m)")
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(True, alpha=0.3)

    ax = axes[2]
    for i, leg in enumerate(LEGS):
        plan = column(rows, f"contact_plan_{leg}")
        meas = column(rows, f"contact_sim_{leg}")
        base = 2 * (len(LEGS) - 1 - i)
        ax.fill_between(t, base + 0.55, [base + 0.55 + 0.4 * c for c in plan], step="post",
                        color="tab:blue", linewidth=0)
        ax.fill_between(t, base + 0.05, [base + 0.05 + 0.4 * c for c in meas], step="post",
                        color="tab:gray", linewidth=0)
    ax.set_yticks([2 * (len(LEGS) - 1 - i) + 0.5 for i in range(len(LEGS))])
    ax.set_yticklabels(LEGS)
    ax.set_ylabel("contact (blue plan, grey sim)")
    ax.set_xlabel("t (s)")
    ax.grid(True, axis="x", alpha=0.3)

    ax = axes[3]
    solve = [float(r["solve_ms"]) for r in rows]
    ax.hist(solve, bins=50, color="tab:green")
    ms = metrics["mpc_solve_ms"]
    ax.set_xlabel(f"MPC solve time (ms; logged samples): p50 {ms['p50']:.2f}, "
                  f"p99 {ms['p99']:.2f}, max {ms['max']:.2f}")
    ax.set_ylabel("count")

    fig.tight_layout()
    png = os.path.join(out_dir, "summary.png")
    fig.savefig(png, dpi=90)
    print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
