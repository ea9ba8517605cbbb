#!/usr/bin/env python3
"""Coefficients of `atan::atan_ratio`: A(z) = atan(√z)/√z on [0, 1] as a
polynomial in z, from Chebyshev interpolation at 60 digits (mpmath), rounded
to f64 (20 terms) and to f32 (9 terms), with the worst relative error of the
Estrin evaluation the runtime uses, each operation rounded (f32 emulated by
rounding every result).

    pip install mpmath && python3 mechgen/runtime/scripts/fit_atan_ratio.py

Prints the two Rust tables; one-off (the runtime does not run it).
"""
import random
import struct

import mpmath as mp

mp.mp.dps = 60


def ratio(z):
    z = mp.mpf(z)
    if z == 0:
        return mp.mpf(1)
    t = mp.sqrt(z)
    return mp.atan(t) / t


def interpolate(n):
    """Monomial coefficients of the degree-n interpolant at Chebyshev nodes of [0, 1]."""
    nodes = [(mp.cos(mp.pi * (k + mp.mpf(1) / 2) / (n + 1)) + 1) / 2 for k in range(n + 1)]
    vandermonde = mp.matrix([[x**j for j in range(n + 1)] for x in nodes])
    c = mp.lu_solve(vandermonde, mp.matrix([ratio(x) for x in nodes]))
    return [c[j] for j in range(n + 1)]


def to_f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def estrin(cs, z, rnd):
    level, power = list(cs), z
    while len(level) > 1:
        level = [
            rnd(level[i] + rnd(power * level[i + 1])) if i + 1 < len(level) else level[i]
            for i in range(0, len(level), 2)
        ]
        power = rnd(power * power)
    return level[0]


def worst_ulp(cs, rnd, eps, samples=6000):
    rng = random.Random(1)
    worst = 0
    for i in range(samples):
        z = rnd(i / (samples - 1) if i % 2 else rng.uniform(0, 1))
        e = abs((mp.mpf(estrin(cs, z, rnd)) - ratio(z)) / ratio(z)) / eps
        worst = max(worst, e)
    return float(worst)


for name, terms, rnd, eps in [
    ("ATAN_RATIO_F64", 20, float, mp.mpf(2) ** -52),
    ("ATAN_RATIO_F32", 9, to_f32, mp.mpf(2) ** -23),
]:
    cs = [rnd(float(c)) for c in interpolate(terms - 1)]
    print(f"// relative error on [0, 1] at most {worst_ulp(cs, rnd, eps):.2f} ε ({name[-3:].lower()})")
    print(f"const {name}: [f64; {terms}] = [")
    for c in cs:
        print(f"    {c!r},")
    print("];")
