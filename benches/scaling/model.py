#!/usr/bin/env python3
"""A model, not a measurement: the time per step of the sheared rod scene on P ranks, from what was
measured on this machine (benches/scaling/README.md), for P = 64, 512, 4096, and the smallest scene at
which each rank count reaches a parallel efficiency of 0.5 and of 0.8.

Per rank: n = N/P own spheres in a cube of side a = L / P^(1/3) (a 3-D cut; today's slabs stop at
L / reach ranks), L from N = phi L^3 / v_sphere.
  compute   t_c n (1 + k_g g),  g = ((a + 2 h)^3 - a^3) / a^3 the held ghosts per own sphere (whole rods
            within reach: h = rod length + ghost range), k_g the measured cost of a ghost against an own sphere
  exchange  m alpha + 72 B n_f beta,  n_f = n ((a + 2 w)^3 - a^3) / a^3 the followers (w = ghost range),
            m = 26 neighbours
  status    alpha log2 P (one small all-gather per step)
  refresh   today: t_r N per step on every rank whatever P (the whole is assembled: O(N));
            with migration of the crossing bodies only: the exchange's cost again every 50 steps
usage: model.py [t_c_ns] [t_r_ns] [alpha_us] [beta_ns_per_byte]
"""
import math
import sys

a = sys.argv[1:]
t_c = float(a[0]) * 1e-9 if len(a) > 0 else 100e-9  # s per own sphere and step, one rank (measured)
t_r = float(a[1]) * 1e-9 if len(a) > 1 else 20e-9  # s per sphere (whole) and step of today's refreshes
alpha = float(a[2]) * 1e-6 if len(a) > 2 else 40e-6  # s per message round (measured, shared memory here)
beta = float(a[3]) * 1e-9 if len(a) > 3 else 1.0e-9  # s per byte (measured here)
k_g = 0.66  # a held ghost costs 0.66 of an own sphere (measured: 200k spheres, 2 ranks)
d, phi, rod, w = 1e-3, 0.1, 6e-3, 1.5e-3  # sphere diameter, solid fraction, rod length, ghost range (m)
v_sphere = math.pi / 6 * d**3


def step_time(n_total, p, refresh):
    length = (n_total * v_sphere / phi) ** (1 / 3)
    n = n_total / p
    if p == 1:
        return t_c * n
    side = length / p ** (1 / 3)
    shell = lambda h: ((side + 2 * h) ** 3 - side**3) / side**3
    ghosts = min(shell(rod + w), p - 1)
    followers = n * min(shell(w), p - 1)
    compute = t_c * n * (1 + k_g * ghosts)
    exchange = 26 * alpha + 72 * followers * beta
    status = alpha * math.log2(p)
    refresh_cost = t_r * n_total if refresh == "today" else exchange / 50
    return compute + exchange + status + refresh_cost


def efficiency(n_total, p, refresh):
    return step_time(n_total, 1, refresh) / (p * step_time(n_total, p, refresh))


def pays_off(p, refresh, target):
    for exponent in range(40, 121):
        n_total = 10 ** (exponent / 10)
        if efficiency(n_total, p, refresh) >= target:
            return n_total
    return math.inf


print(f"t_c = {t_c * 1e9:.0f} ns, t_r = {t_r * 1e9:.0f} ns, alpha = {alpha * 1e6:.1f} us, beta = {beta * 1e9:.2f} ns/B")
print("| ranks | refresh | E at 10^6 | E at 10^8 | spheres for E >= 0.5 | spheres for E >= 0.8 |")
print("|---|---|---|---|---|---|")
for p in (64, 512, 4096):
    for refresh in ("today", "migrating"):
        e6, e8 = efficiency(1e6, p, refresh), efficiency(1e8, p, refresh)
        half, most = pays_off(p, refresh, 0.5), pays_off(p, refresh, 0.8)
        show = lambda n: "never" if math.isinf(n) else f"{n:.1e}"
        print(f"| {p} | {refresh} | {e6:.2f} | {e8:.2f} | {show(half)} | {show(most)} |")
