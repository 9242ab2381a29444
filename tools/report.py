#!/usr/bin/python3
"""ddmr report: the paper's figures from a run log (the CSV of `ddmr sim --csv` or
`ddmr run --csv`), as PNG files, plus summary.md with the metrics and Table III-style errors
at the numbered corner points. Needs python3-matplotlib (Debian).

Usage: report.py RUN.csv --out DIR [--title TEXT]"""

import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"ddmr report: {path}: no rows")
    cols = {k: [float(r[k]) for r in rows] for k in rows[0].keys()}
    return cols


def position_3sigma(xx, xy, yy):
    """Semi-axes (m) of the 3-sigma position ellipse: the 2x2's eigenvalues in closed form."""
    mean, radius = (xx + yy) / 2, math.hypot((xx - yy) / 2, xy)
    return 3 * math.sqrt(max(mean + radius, 0.0)), 3 * math.sqrt(max(mean - radius, 0.0))


def motion_end_index(c):
    """Last row of the motion: where the reference's arc length stops growing."""
    s = c["s_ref"]
    last = len(s) - 1
    final = s[last]
    for i, v in enumerate(s):
        if v >= final - 1e-9:
            return i
    return last


def corner_points(c, end, min_gap_m=0.3, min_kappa=1.5):
    """Start, then local maxima of |kappa| (tighter than 1/min_kappa m) at least min_gap_m of
    arc length apart, then the end: the points the paper numbers in Fig. 7 and Table III."""
    k = [abs(v) for v in c["kappa_ref"][: end + 1]]
    s = c["s_ref"]
    idx = [0]
    candidates = [i for i in range(1, end) if k[i] >= min_kappa and k[i] >= k[i - 1] and k[i] >= k[i + 1]]
    candidates.sort(key=lambda i: -k[i])
    chosen = []
    for i in candidates:
        if all(abs(s[i] - s[j]) >= min_gap_m for j in chosen):
            chosen.append(i)
    idx += sorted(chosen)
    if s[end] - s[idx[-1]] > min_gap_m / 2:
        idx.append(end)
    return idx


def actual_velocities(c):
    """v and omega of the robot from its ground-truth pose (central differences)."""
    t, x, y, th = c["t"], c["x_true"], c["y_true"], c["theta_true"]
    v, w = [0.0] * len(t), [0.0] * len(t)
    for i in range(1, len(t) - 1):
        dt = t[i + 1] - t[i - 1]
        if dt <= 0:
            continue
        dx, dy = x[i + 1] - x[i - 1], y[i + 1] - y[i - 1]
        dth = math.remainder(th[i + 1] - th[i - 1], 2 * math.pi)
        heading = th[i]
        v[i] = (dx * math.cos(heading) + dy * math.sin(heading)) / dt
        w[i] = dth / dt
    return v, w


def save(fig, out, name, written):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--latency", default="", help="latency histogram CSV (default: RUN.latency.csv if present)")
    a = ap.parse_args()
    if not os.path.exists(a.csv):
        raise SystemExit(f"ddmr report: {a.csv}: no such file")
    os.makedirs(a.out, exist_ok=True)
    c = load(a.csv)
    need = ["t", "x_ref", "y_ref", "theta_ref", "v_ref", "omega_ref", "kappa_ref", "s_ref", "x_true",
            "y_true", "theta_true", "e_x", "e_y", "e_theta", "e", "e_theta_true", "kp", "ki", "kd",
            "wheel_left_cmd", "wheel_right_cmd", "wheel_left", "wheel_right"]
    missing = [k for k in need if k not in c]
    if missing:
        raise SystemExit(f"ddmr report: {a.csv}: missing columns {', '.join(missing)} (not a ddmr run log?)")
    title = a.title or os.path.basename(a.csv)
    end = motion_end_index(c)
    t = c["t"]
    written = []
    corners = corner_points(c, end)

    # Fig. 7: desired and actual trajectories, corner points numbered.
    fig, ax = plt.subplots(figsize=(6.5, 7))
    ax.plot(c["x_ref"], c["y_ref"], "--", color="tab:orange", label="desired")
    ax.plot(c["x_true"], c["y_true"], color="tab:blue", lw=1.2, label="actual (ground truth)")
    for n, i in enumerate(corners):
        ax.plot(c["x_ref"][i], c["y_ref"][i], "ko", ms=4)
        ax.annotate(str(n), (c["x_ref"][i], c["y_ref"][i]), textcoords="offset points", xytext=(5, 5))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"Trajectory (paper Fig. 7): {title}")
    ax.legend()
    ax.grid(True, alpha=0.3)
    save(fig, a.out, "trajectory.png", written)

    # Fig. 4b: radius of curvature along the path.
    s = c["s_ref"][: end + 1]
    rho = [min(100.0, 1.0 / abs(k)) if abs(k) > 1e-9 else 100.0 for k in c["kappa_ref"][: end + 1]]
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.semilogy(s, rho, color="tab:green", label="radius of curvature")
    ax.set_xlabel("arc length s (m)")
    ax.set_ylabel("radius (m), capped at 100")
    ax.set_title("Radius of curvature (paper Fig. 4b)")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    save(fig, a.out, "curvature_radius.png", written)

    # Fig. 5: desired v and omega.
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    a1.plot(t, c["v_ref"], color="tab:orange", label="v_d")
    a1.set_ylabel("v (m/s)")
    a1.legend()
    a2.plot(t, c["omega_ref"], color="tab:red", label="omega_d")
    a2.set_ylabel("omega (rad/s)")
    a2.set_xlabel("t (s)")
    a2.legend()
    a1.set_title("Desired linear and angular velocity (paper Fig. 5)")
    for x in (a1, a2):
        x.grid(True, alpha=0.3)
    save(fig, a.out, "desired_velocities.png", written)

    # Fig. 6: K_P, K_I, K_D over time.
    fig, axes = plt.subplots(3, 1, figsize=(7, 6), sharex=True)
    for ax, key, name in zip(axes, ["kp", "ki", "kd"], ["K_P (1/s)", "K_I (1/s^2)", "K_D (-)"]):
        ax.plot(t, c[key], label=name)
        ax.ticklabel_format(axis="y", useOffset=False)
        ax.set_ylabel(name)
        ax.legend(loc="upper right")
        ax.grid(True, alpha=0.3)
    axes[0].set_title("Gains of the x channel over time (paper Fig. 6)")
    axes[-1].set_xlabel("t (s)")
    save(fig, a.out, "gains.png", written)

    # Fig. 8: position and heading errors.
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    a1.plot(t, [v * 1e3 for v in c["e"]], color="k", label="|e| (ground truth)")
    a1.plot(t, [v * 1e3 for v in c["e_x"]], lw=0.8, label="e_x (robot frame)")
    a1.plot(t, [v * 1e3 for v in c["e_y"]], lw=0.8, label="e_y (robot frame)")
    a1.set_ylabel("position error (mm)")
    a1.legend()
    a2.plot(t, [math.degrees(v) for v in c["e_theta_true"]], color="tab:purple", label="e_theta")
    a2.set_ylabel("heading error (deg)")
    a2.set_xlabel("t (s)")
    a2.legend()
    a1.set_title("Position and heading errors (paper Fig. 8)")
    for x in (a1, a2):
        x.grid(True, alpha=0.3)
    save(fig, a.out, "errors.png", written)

    # Fig. 9: desired against actual v and omega.
    v_act, w_act = actual_velocities(c)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    a1.plot(t, c["v_ref"], "--", color="tab:orange", label="desired")
    a1.plot(t, v_act, color="tab:blue", lw=0.8, label="actual")
    a1.set_ylabel("v (m/s)")
    a1.legend()
    a2.plot(t, c["omega_ref"], "--", color="tab:orange", label="desired")
    a2.plot(t, w_act, color="tab:blue", lw=0.8, label="actual")
    a2.set_ylabel("omega (rad/s)")
    a2.set_xlabel("t (s)")
    a2.legend()
    a1.set_title("Desired and actual velocities (paper Fig. 9)")
    for x in (a1, a2):
        x.grid(True, alpha=0.3)
    save(fig, a.out, "velocities.png", written)

    # Fig. 10: wheel speeds.
    fig, ax = plt.subplots(figsize=(7, 3.8))
    ax.plot(t, c["wheel_left"], color="tab:blue", label="left (omega_1), measured")
    ax.plot(t, c["wheel_right"], color="tab:red", label="right (omega_2), measured")
    ax.plot(t, c["wheel_left_cmd"], ":", color="tab:blue", lw=0.8, label="left, commanded")
    ax.plot(t, c["wheel_right_cmd"], ":", color="tab:red", lw=0.8, label="right, commanded")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("wheel speed (rad/s)")
    ax.set_title("Wheel speeds (paper Fig. 10)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    save(fig, a.out, "wheel_speeds.png", written)

    # The loop-latency histogram of a real-time run.
    latency = a.latency or os.path.splitext(a.csv)[0] + ".latency.csv"
    if os.path.exists(latency):
        lat = load(latency)
        fig, ax = plt.subplots(figsize=(7, 3.8))
        us, wake, ex = lat["bucket_us"], lat["wake_count"], lat["exec_count"]
        # The histogram's last bucket is the overflow (>= its index in us): shown in the legend.
        overflow_wake = overflow_exec = 0.0
        if len(us) > 1 and us[-1] - us[-2] > 1:
            overflow_wake, overflow_exec = wake[-1], ex[-1]
            us, wake, ex = us[:-1], wake[:-1], ex[:-1]
        total = sum(wake) + overflow_wake
        def pct(q):
            seen = 0.0
            for u, n in zip(us, wake):
                seen += n
                if seen >= q * total:
                    return u + 1
            return float("nan")
        ax.bar(us, wake, width=1.0, color="tab:blue",
               label=f"wake-up latency (p50 {pct(0.5):.0f}, p99 {pct(0.99):.0f} us; {overflow_wake:.0f} over range)")
        ax.bar(us, ex, width=1.0, color="tab:orange", alpha=0.6,
               label=f"execution time ({overflow_exec:.0f} over range)")
        ax.set_yscale("log")
        ax.set_xlabel("microseconds (1 us buckets)")
        ax.set_ylabel("cycles")
        ax.set_title("Control-loop latency histogram")
        ax.legend()
        ax.grid(True, alpha=0.3)
        save(fig, a.out, "latency.png", written)

    # summary.md
    e = c["e"][: end + 1]
    th = c["e_theta_true"][: end + 1]
    wheel = max(max(abs(v) for v in c["wheel_left"]), max(abs(v) for v in c["wheel_right"]))
    lines = [f"# Run report: {title}", "", "| metric | value |", "|---|---:|",
             f"| max position error | {max(e) * 1e3:.4f} mm |",
             f"| rms position error | {math.sqrt(sum(v * v for v in e) / len(e)) * 1e3:.4f} mm |",
             f"| max heading error | {max(abs(v) for v in th) * 180 / math.pi:.4f} deg |",
             f"| final position error | {c['e'][-1] * 1e3:.4f} mm |",
             f"| peak wheel speed | {wheel:.3f} rad/s |",
             f"| path length (desired) | {c['s_ref'][end]:.3f} m |",
             f"| duration of the motion | {t[end]:.2f} s |"]
    if "cov_xx" in c:  # a log from before the covariance columns has none
        major, minor = position_3sigma(c["cov_xx"][-1], c["cov_xy"][-1], c["cov_yy"][-1])
        lines.append(f"| estimate's 3-sigma at the end | {major * 1e3:.3f} mm x {minor * 1e3:.3f} mm, "
                     f"heading {math.degrees(3 * math.sqrt(max(c['cov_tt'][-1], 0.0))):.4f} deg |")
    lines += ["",
             "## Errors at the numbered points (as the paper's Table III)", "",
             "| point | t (s) | e_x (mm) | e_y (mm) | e_theta (deg) | e (mm) |",
             "|---:|---:|---:|---:|---:|---:|"]
    for n, i in enumerate(corners):
        lines.append(f"| {n} | {t[i]:.2f} | {c['e_x'][i] * 1e3:.4f} | {c['e_y'][i] * 1e3:.4f} | "
                     f"{math.degrees(c['e_theta_true'][i]):.4f} | {c['e'][i] * 1e3:.4f} |")
    lines += ["", "e_x and e_y are in the robot frame as the controller saw them; e and e_theta are "
              "against the ground truth (against the estimate for backends without one).", "",
              "## Figures", ""] + [f"- `{os.path.basename(p)}`" for p in written]
    with open(os.path.join(a.out, "summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"report: {len(written)} figures and summary.md in {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
