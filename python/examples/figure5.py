#!/usr/bin/env python3
"""The paper's Fig. 5: the velocity-based mobility index eta_vmp along the three sweeps of Table 1.

    Case I    u_1 from 0.1 u_fd to 2 u_fd, u_2 = u_fd
    Case II   u_1 = u_fd, u_2 from 0.1 u_fd to 2 u_fd
    Case III  u_1 from 0.1 u_fd to 2 u_fd, u_2 = 2.1 u_fd - u_1

Marks the maximum of Case III (Table 2: eta_max = 0.880 at u_1 = 4.774, u_2 = 4.256 in the
paper) and, in Cases I and II, the ratios where an axle's circumferential force is zero (the
paper's "reasonable boundaries"), with the increase of eta_vmp between them (paper: 19 % and
42 %). Writes a PNG (matplotlib, Agg backend: no display needed) and prints the numbers.

    python3 figure5.py --out figure5.png [--vehicle FILE] [--points N]
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after choosing the backend)

import vds  # noqa: E402

CASES = (
    ("I", "Case I: $u_1$ swept, $u_2 = u_{fd}$", "tab:blue"),
    ("II", "Case II: $u_1 = u_{fd}$, $u_2$ swept", "tab:orange"),
    ("III", "Case III: $u_1$ swept, $u_2 = 2.1\\,u_{fd} - u_1$", "tab:green"),
)


def axle_ratios(vehicle, u1, u2):
    """Per-wheel ratios: u1 on axle 1, u2 on axle 2, u_fd elsewhere (as the sweeps do)."""
    d = vehicle.describe()
    u_fd = d["u_fd"]
    return [u1 if a == 1 else u2 if a == 2 else u_fd for a in d["wheels"]["axle"]]


def boundary_increase(vehicle, sweep):
    """The two zero-force ratios of a Case I or II sweep and the eta_vmp increase [%] from the
    larger swept ratio to the smaller (the paper's 'reasonable boundaries')."""
    zeros = sorted(sweep["zero_force"], key=lambda z: z["u"])
    if len(zeros) < 2:
        return None
    lo, hi = zeros[0], zeros[-1]
    eta_lo = vds.evaluate(vehicle, axle_ratios(vehicle, lo["u1"], lo["u2"]))["eta_vmp"]
    eta_hi = vds.evaluate(vehicle, axle_ratios(vehicle, hi["u1"], hi["u2"]))["eta_vmp"]
    return lo["u"], hi["u"], 100.0 * (eta_lo / eta_hi - 1.0)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="figure5.png", help="PNG to write (default figure5.png)")
    ap.add_argument("--vehicle", help="vehicle file (default: the preset paper-4x4)")
    ap.add_argument("--points", type=int, default=381, help="points per sweep (default 381)")
    a = ap.parse_args(argv)
    vehicle = vds.load_vehicle(a.vehicle) if a.vehicle else vds.preset("paper-4x4")
    u_fd = vehicle.describe()["u_fd"]

    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    for case, label, color in CASES:
        s = vds.sweep(vehicle, case, points=a.points)
        ax.plot(s["p"], s["eta_vmp"], color=color, label=label)
        if case == "III" and s["optimum"]:
            o = s["optimum"]
            ax.plot(o["p"], o["eta_vmp"], "o", color=color)
            ax.annotate(f"$\\eta_{{vmp}}^{{max}}$ = {o['eta_vmp']:.3f}\n$u_1$ = {o['u1']:.3f}, "
                        f"$u_2$ = {o['u2']:.3f}", (o["p"], o["eta_vmp"]), xytext=(12, -38),
                        textcoords="offset points", fontsize=8)
            print(f"Case III: eta_max = {o['eta_vmp']:.6f} at u1 = {o['u1']:.6f}, "
                  f"u2 = {o['u2']:.6f} (paper, Table 2: 0.880 at 4.774, 4.256)")
        if case in ("I", "II"):
            b = boundary_increase(vehicle, s)
            for z in s["zero_force"]:
                ax.axvline(z["u"], color=color, lw=0.7, ls=":")
            if b:
                paper = ("19 %" if case == "I" else
                         "42 %, which its own boundaries do not give: docs/model.md")
                print(f"Case {case}: zero-force ratios {b[0]:.3f} and {b[1]:.3f}; eta_vmp "
                      f"increases by {b[2]:.1f} % between them (paper: {paper})")
    ax.axhline(1.0, color="0.6", lw=0.6)
    ax.axvline(u_fd, color="0.6", lw=0.6, ls="--")
    ax.set_xlabel("swept gear ratio ($u_1$ in Cases I and III, $u_2$ in Case II) [-]")
    ax.set_ylabel("$\\eta_{vmp}$ [-]")
    ax.set_title(f"Velocity-based mobility index along the Table 1 sweeps ({vehicle.name})",
                 fontsize=10)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
