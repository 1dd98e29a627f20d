#!/usr/bin/env python3
"""Linear stability of a 2D particle lattice under a uniform positive SPH pressure (fluid README, "Known failure
modes": "Which lattice is stable").

With a uniform pressure p the symmetric SPH pressure force is -(2 p m / rho^2) sum_j grad_i W(x_i - x_j): the
particles move in the potential U = (p m / rho^2) sum_i sum_j W_ij. A Bravais lattice is stable in it when the
Hessian of U is positive semi-definite for every wave vector k:

    D(k) = sum_j (1 - cos(k . r_j)) H_W(r_j),   H_W = W''(r) r^ r^T + (W'(r) / r) (1 - r^ r^T),

the sum over the lattice points r_j within the support H. A displacement along G(k) = sum_j grad W(r_j) sin(k . r_j)
changes the density at first order and is held by the equation of state (the speed of sound), so only the
direction across G(k) (both directions where G vanishes) relies on D(k). The script prints, per kernel, lattice
and support factor H/d, the smallest such eigenvalue over the Brillouin zone (negative: unstable) and the lattice's
kernel sum sum_j d^2 W(r_j). Units: d = 1.

Usage: tools/lattice_stability.py [--samples N]   (needs python3-numpy)
"""
import argparse

import numpy as np


def cubic_spline(H):
    # usph's cubic spline (sdk/include/usph/kernels.hpp), 2D, support H (h = H/2).
    s = 40.0 / (7.0 * np.pi * H * H)

    def w(r):
        q = r / H
        return np.where(q <= 0.5, s * (6 * (q**3 - q**2) + 1), np.where(q < 1, s * 2 * (1 - q) ** 3, 0.0))

    def dw(r):
        q = r / H
        return np.where(q <= 0.5, s * (18 * q * q - 12 * q) / H, np.where(q < 1, -6 * s * (1 - q) ** 2 / H, 0.0))

    def d2w(r):
        q = r / H
        return np.where(q <= 0.5, s * (36 * q - 12) / H**2, np.where(q < 1, 12 * s * (1 - q) / H**2, 0.0))

    return w, dw, d2w


def wendland_c2(H):
    s = 7.0 / (np.pi * H * H)

    def w(r):
        q = r / H
        return np.where(q < 1, s * (1 - q) ** 4 * (1 + 4 * q), 0.0)

    def dw(r):
        q = r / H
        return np.where(q < 1, s * (-20 * q * (1 - q) ** 3) / H, 0.0)

    def d2w(r):
        q = r / H
        return np.where(q < 1, s * (-20 * (1 - q) ** 3 + 60 * q * (1 - q) ** 2) / H**2, 0.0)

    return w, dw, d2w


def lattice_points(kind, H):
    """Points within H of the origin (origin excluded), area per point 1 (d = 1)."""
    reach = int(H) + 3
    pts = []
    a = np.sqrt(2.0 / np.sqrt(3.0))  # hexagonal: a * (a sqrt(3)/2) = 1
    for i in range(-reach, reach + 1):
        for j in range(-reach, reach + 1):
            x, y = (i, j) if kind == "square" else (a * (i + 0.5 * j), a * np.sqrt(3.0) / 2 * j)
            r = np.hypot(x, y)
            if 0 < r < H:
                pts.append((x, y))
    return np.array(pts)


def smallest_transverse_eigenvalue(kernel, kind, factor, samples):
    w, dw, d2w = kernel(factor)
    p = lattice_points(kind, factor)
    r = np.hypot(p[:, 0], p[:, 1])
    u = p / r[:, None]
    outer = u[:, :, None] * u[:, None, :]
    hess = d2w(r)[:, None, None] * outer + (dw(r) / r)[:, None, None] * (np.eye(2)[None] - outer)
    grad = (dw(r) / r)[:, None] * p
    worst = np.inf
    for kx in np.linspace(-np.pi, np.pi, samples):
        for ky in np.linspace(-np.pi, np.pi, samples):
            if kx == 0 and ky == 0:
                continue
            phase = p @ np.array([kx, ky])
            D = ((1 - np.cos(phase))[:, None, None] * hess).sum(0)
            G = (np.sin(phase)[:, None] * grad).sum(0)
            n = np.linalg.norm(G)
            if n > 1e-9 * np.abs(grad).max():
                t = np.array([-G[1], G[0]]) / n
                worst = min(worst, t @ D @ t)
            else:
                worst = min(worst, np.linalg.eigvalsh(D).min())
    kernel_sum = w(r).sum() + w(np.array([0.0]))[0]
    return worst, kernel_sum


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--samples", type=int, default=61, help="wave vectors per axis over [-pi, pi] (default 61)")
    args = ap.parse_args()
    print("kernel        lattice    H/d   smallest transverse eigenvalue   kernel sum   verdict")
    for name, kernel in (("cubic spline", cubic_spline), ("Wendland C2", wendland_c2)):
        for kind in ("square", "hexagonal"):
            for factor in (1.8, 2.0, 2.2, 2.4, 2.6, 3.0, 4.0):
                worst, ks = smallest_transverse_eigenvalue(kernel, kind, factor, args.samples)
                verdict = "unstable" if worst < -1e-6 else "stable"
                print(f"{name:13s} {kind:10s} {factor:4.1f}   {worst:+.4e}                      {ks:.5f}      {verdict}")


if __name__ == "__main__":
    main()
