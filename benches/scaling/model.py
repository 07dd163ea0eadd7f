#!/usr/bin/env python3
"""A model, not a measurement: the time per step of the sheared rod scene on P ranks, from what was
measured on this machine (benches/scaling/README.md), for P = 64, 512, 4096, and the smallest scene at
which each rank count reaches a parallel efficiency of 0.5 and of 0.8.

Per rank: n = N/P own spheres in a column L x a x a, a = L / P^(1/2): the sheared cell's grid of parts
across y and z (x, whose images slide, is never cut), L from N = phi L^3 / v_sphere; a grid of columns
thinner than the ghost range is refused (P > (L / w)^2: no efficiency). With dims = 3 (a scene without
sliding images, e.g. a cube of rods under gravity, cut on all three axes), a cube of side a = L / P^(1/3)
and 26 neighbours; the shells below in d dimensions, ((a + 2 h)^d - a^d) / a^d.
  compute   t_c n (1 + k_g g),  g = ((a + 2 h)^2 - a^2) / a^2 the held ghosts per own sphere: since
            2026-12-24 the followers alone (h = w, the ghost range; before, whole rods within reach of the
            own rods' span: h = rod length + w, argument `ghosts` = rods), k_g the measured cost of a ghost against an own sphere
  exchange  m alpha + 72 B n_f beta,  n_f = n ((a + 2 w)^2 - a^2) / a^2 the followers (w = ghost range),
            m = 8 neighbours
  status    alpha log2 P (one small all-gather per step)
  refresh   t_m n (1 + g) / R: the bodies migrate (the work of one part's held spheres, t_m each) every R
            steps (the parts are refreshed when fluctuations could have used up the ghost margin)
  sampling  every S steps a sample of the stress: summed part by part ("parts' sums", since 2026-12-24),
            (alpha log2 P + P b_s beta) / S for the gather of every part's sums (b_s bytes each) to all;
            or, as before, assembling the whole on every rank ("whole assembled"), t_a N / S, O(N)
usage: model.py [t_c_ns] [t_m_ns] [R_steps] [t_a_ns] [S_steps] [alpha_us] [beta_ns_per_byte] [b_s_bytes] [dims]
       [followers|rods]
"""
import math
import sys

a = sys.argv[1:]
t_c = float(a[0]) * 1e-9 if len(a) > 0 else 100e-9  # s per own sphere and step, one rank (measured)
t_m = float(a[1]) * 1e-9 if len(a) > 1 else 1.8e-6  # s per held sphere of a refresh (measured)
R = float(a[2]) if len(a) > 2 else 1000.0  # steps between refreshes (measured)
t_a = float(a[3]) * 1e-9 if len(a) > 3 else 2.0e-6  # s per sphere (whole) of assembling it to be read (measured)
S = float(a[4]) if len(a) > 4 else 278.0  # steps between samples (the bench scenes' 0.01 strain)
alpha = float(a[5]) * 1e-6 if len(a) > 5 else 40e-6  # s per message round (measured, shared memory here)
beta = float(a[6]) * 1e-9 if len(a) > 6 else 1.0e-9  # s per byte (measured here)
b_s = float(a[7]) if len(a) > 7 else 4000.0  # bytes of one part's sample sums (measured)
dims = int(a[8]) if len(a) > 8 else 2  # axes cut: 2 for the sheared cell (y, z), 3 without sliding images
held = a[9] if len(a) > 9 else "followers"  # the ghosts held: "followers" (today) or "rods" (whole, before)
k_g = 0.66  # a held ghost costs 0.66 of an own sphere (measured: 200k spheres, 2 ranks)
d, phi, rod, w = 1e-3, 0.1, 6e-3, 1.5e-3  # sphere diameter, solid fraction, rod length, ghost range (m)
v_sphere = math.pi / 6 * d**3


def step_time(n_total, p, reading):
    length = (n_total * v_sphere / phi) ** (1 / 3)
    n = n_total / p
    if p == 1:
        return t_c * n
    side = length / p ** (1 / dims)
    if side < w:
        return math.inf  # refused: boxes thinner than the ghost range
    shell = lambda h: ((side + 2 * h) ** dims - side**dims) / side**dims
    ghosts = min(shell(w) if held == "followers" else shell(rod + w), p - 1)
    followers = n * min(shell(w), p - 1)
    compute = t_c * n * (1 + k_g * ghosts)
    exchange = (3**dims - 1) * alpha + 72 * followers * beta
    status = alpha * math.log2(p)
    refresh = t_m * n * (1 + ghosts) / R
    if reading == "whole assembled":
        sample = t_a * n_total / S
    else:
        sample = (alpha * math.log2(p) + p * b_s * beta) / S
    return compute + exchange + status + refresh + sample


def efficiency(n_total, p, reading):
    # One rank reads its own state: no assembly (as `dem` alone does).
    return t_c * n_total / (p * step_time(n_total, p, reading))


def pays_off(p, reading, target):
    for exponent in range(40, 121):
        n_total = 10 ** (exponent / 10)
        if efficiency(n_total, p, reading) >= target:
            return n_total
    return math.inf


print(
    f"t_c = {t_c * 1e9:.0f} ns, t_m = {t_m * 1e9:.0f} ns every {R:.0f} steps, t_a = {t_a * 1e9:.0f} ns every {S:.0f} "
    f"steps, alpha = {alpha * 1e6:.1f} us, beta = {beta * 1e9:.2f} ns/B, b_s = {b_s:.0f} B, a grid across {dims} axes, ghosts: {held}"
)
print("| ranks | samples | E at 10^6 | E at 10^8 | spheres for E >= 0.5 | spheres for E >= 0.8 |")
print("|---|---|---|---|---|---|")
for p in (64, 512, 4096):
    for reading in ("whole assembled", "parts' sums"):
        e6, e8 = efficiency(1e6, p, reading), efficiency(1e8, p, reading)
        half, most = pays_off(p, reading, 0.5), pays_off(p, reading, 0.8)
        show = lambda n: "never" if math.isinf(n) else f"{n:.1e}"
        print(f"| {p} | {reading} | {e6:.2f} | {e8:.2f} | {show(half)} | {show(most)} |")
