#!/usr/bin/python3
"""hyq_plot: the paper's figures regenerated from a trace (MCAP).

    hyq_plot fig4 TRACE OUT.png   constant push (paper Fig. 4): y_p, y_h and the
                                  CoM distance to the support line under the rising force
    hyq_plot fig5 TRACE OUT.png   tracking (paper Fig. 5): y_h reference vs y_h,
                                  the pivot y_p leaning, stance-leg torques
    hyq_plot fig6 TRACE OUT.png   walking (paper Fig. 6): modes over time with L,
                                  L_dot and the CoM distance to the line

The trace is read through hyq_trace (next to this script), so every field is
decoded from the IDL stored in the trace. Runs with Debian's python3 and
python3-matplotlib (deploy/debian-packages.txt).
"""
import csv
import io
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TRACE_TOOL = os.path.join(HERE, "hyq_trace")
STANCE_NAMES = {1: "LF-RH", 2: "RF-LH"}
BALANCER_MODES = {0: "idle", 1: "full stance", 2: "lift-off", 3: "balance", 4: "refused", 5: "touch-down"}
MOTION_MODES = {0: "FullStance", 1: "LiftOff14", 2: "MoveAlongLine23", 3: "LineIntersection14",
                4: "TouchDown14", 5: "LiftOff23", 6: "MoveAlongLine14", 7: "LineIntersection23",
                8: "TouchDown23", 9: "Balance"}


def read_topic(trace, topic):
    """Rows of one topic as dicts of floats (enum names kept as strings)."""
    out = subprocess.run([TRACE_TOOL, "csv", trace, topic], check=True, capture_output=True, text=True).stdout
    rows = []
    for r in csv.DictReader(io.StringIO(out)):
        row = {}
        for k, v in r.items():
            try:
                row[k] = float(v)
            except (TypeError, ValueError):
                row[k] = v
        rows.append(row)
    return rows


def t_of(rows):
    return [r["header.stamp_ns"] * 1e-9 for r in rows]


def enum_value(v, names):
    if isinstance(v, float):
        return int(v)
    for k, n in names.items():
        if n == v:
            return k
    return -1


def fig4(trace, out):
    bal = read_topic(trace, "hyq/balancer/state")
    dist = read_topic(trace, "hyq/sim/disturbance")
    t = t_of(bal)
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    ax[0].plot(t, [r["y_p"] for r in bal], label="$y_p$")
    ax[0].plot(t, [r["y_h"] for r in bal], label="$y_h$")
    ax[0].set_ylabel("rad")
    ax[0].legend(loc="upper left")
    ax[1].plot(t, [r["com_line_distance"] * 100 for r in bal], color="C2")
    ax[1].set_ylabel("CoM to line [cm]")
    # the force: each disturbance holds its level from start to start + duration
    steps = sorted((d["start_ns"] * 1e-9, (d["start_ns"] + d["duration_ns"]) * 1e-9,
                    (d["force[0]"] ** 2 + d["force[1]"] ** 2 + d["force[2]"] ** 2) ** 0.5) for d in dist)
    ft, fv = [], []
    for a, b, f in steps:
        ft += [a, b]
        fv += [f, f]
    ax[2].plot(ft, fv, color="C3")
    ax[2].set_ylabel("push [N]")
    ax[2].set_xlabel("robot time [s]")
    fig.suptitle("Constant push perpendicular to the support line (paper Fig. 4)")
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def fig5(trace, out):
    bal = read_topic(trace, "hyq/balancer/state")
    mc = read_topic(trace, "hyq/motion/command")
    tq = read_topic(trace, "hyq/robot/torque_command")
    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    ax[0].plot(t_of(mc), [r["y_h_preview[0]"] for r in mc], "k--", label="reference $y_d$")
    ax[0].plot(t_of(bal), [r["y_c"] for r in bal], color="C1", alpha=0.7, label="previewed $y_c$")
    ax[0].plot(t_of(bal), [r["y_h"] for r in bal], color="C0", label="$y_h$")
    ax[0].set_ylabel("rad")
    ax[0].legend(loc="upper left")
    ax[1].plot(t_of(bal), [r["y_p"] for r in bal], color="C2", label="$y_p$ (leaning)")
    ax[1].set_ylabel("rad")
    ax[1].legend(loc="upper left")
    stance = [enum_value(r["stance_pair"], STANCE_NAMES) for r in bal]
    pair = max(set(stance), key=stance.count) if stance else 2
    legs = ["rf", "lh"] if pair == 2 else ["lf", "rh"]
    first = {"lf": 0, "rf": 3, "lh": 6, "rh": 9}
    for leg in legs:
        for j, name in enumerate(["haa", "hfe", "kfe"]):
            ax[2].plot(t_of(tq), [r["tau[%d]" % (first[leg] + j)] for r in tq], lw=0.7, label="%s_%s" % (leg, name))
    ax[2].set_ylabel("stance torques [N m]")
    ax[2].set_xlabel("robot time [s]")
    ax[2].legend(loc="upper left", ncol=3, fontsize=8)
    fig.suptitle("Tracking a $y_h$ reference on %s (paper Fig. 5)" % STANCE_NAMES.get(pair, "?"))
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def fig6(trace, out):
    bal = read_topic(trace, "hyq/balancer/state")
    mc = read_topic(trace, "hyq/motion/command")
    fig, ax = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    ax[0].step(t_of(mc), [enum_value(r["mode"], MOTION_MODES) for r in mc], where="post")
    ax[0].set_yticks(list(MOTION_MODES))
    ax[0].set_yticklabels([MOTION_MODES[k] for k in MOTION_MODES], fontsize=7)
    ax[0].set_ylabel("mode")
    ax[1].plot(t_of(bal), [r["L"] for r in bal])
    ax[1].set_ylabel("L [N m s]")
    ax[2].plot(t_of(bal), [r["Ld"] for r in bal], color="C1", label="$\\dot L$")
    # the balancer's momentum-observer estimate of a push (traces recorded
    # before BalancerState had it, or with the observer off: not drawn)
    if any(r.get("external_moment", 0.0) != 0.0 for r in bal):
        ax[2].plot(t_of(bal), [r["external_moment"] for r in bal], color="C3", lw=0.8,
                   label="external moment (estimate)")
        ax[2].legend(loc="upper left", fontsize=8)
    ax[2].set_ylabel("$\\dot L$ [N m]")
    ax[3].plot(t_of(bal), [r["com_line_distance"] * 100 for r in bal], color="C2")
    ax[3].set_ylabel("CoM to line [cm]")
    ax[3].set_xlabel("robot time [s]")
    fig.suptitle("Modes, angular momentum and CoM distance to the line (paper Fig. 6)")
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(argv):
    figs = {"fig4": fig4, "fig5": fig5, "fig6": fig6}
    if len(argv) != 4 or argv[1] not in figs:
        sys.stderr.write(__doc__)
        return 1
    if not os.path.exists(argv[2]):
        sys.stderr.write("hyq_plot: %s: no such trace\n" % argv[2])
        return 2
    figs[argv[1]](argv[2], argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
