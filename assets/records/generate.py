#!/usr/bin/env python3
"""Example measured-style records for `beamlab identify`, SYNTHETIC.

Made by an independent generator (this file, plain Python, no beamlab code):
each mode's equation q'' + 2 zeta w q' + w^2 q = -gamma a_hub is integrated
by RK4 at a fine step and summed into the tip deflection, then spoiled as
real records are (Gaussian noise, an offset, a spreadsheet's format).
Run it again to rebuild the files: python3 assets/records/generate.py
"""
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
# modes of a made-up strip: (f Hz, zeta, participation)
MODES = [(2.63, 0.008, 1.566), (16.46, 0.012, -0.867)]


def quintic(d, tm):
    def hub(t):
        s = min(max(t / tm, 0.0), 1.0)
        p = d * (10 * s**3 - 15 * s**4 + 6 * s**5)
        if t <= 0 or t >= tm:
            return p, 0.0
        a = d / tm**2 * (60 * s - 180 * s**2 + 120 * s**3)
        return p, a
    return hub


def simulate(hub, rate, duration, sub=40, q0=None):
    """Tip deflection (m) at `rate` Hz: RK4 with `sub` steps per sample."""
    h = 1.0 / (rate * sub)
    state = [list(q) for q in (q0 or [(0.0, 0.0)] * len(MODES))]
    out = []
    n = int(round(duration * rate))
    t = 0.0
    for i in range(n):
        out.append(sum(s[0] for s in state))
        for _ in range(sub):
            for m, (f, z, g) in enumerate(MODES):
                w = 2 * math.pi * f

                def acc(tt, q, v):
                    return -g * hub(tt)[1] - 2 * z * w * v - w * w * q

                q, v = state[m]
                k1q, k1v = v, acc(t, q, v)
                k2q, k2v = v + 0.5 * h * k1v, acc(t + 0.5 * h, q + 0.5 * h * k1q, v + 0.5 * h * k1v)
                k3q, k3v = v + 0.5 * h * k2v, acc(t + 0.5 * h, q + 0.5 * h * k2q, v + 0.5 * h * k2v)
                k4q, k4v = v + h * k3v, acc(t + h, q + h * k3q, v + h * k3v)
                state[m] = [q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q),
                            v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)]
            t += h
    return out


def noisy(v, level, rng):
    rms = math.sqrt(sum(x * x for x in v) / len(v))
    return [x + level * rms * rng.gauss(0, 1) for x in v]


HEADER = "# SYNTHETIC record made by assets/records/generate.py (not a measurement)\n"


def move_then_decay(rng):
    rate, duration = 100.0, 12.0
    hub = quintic(0.030, 0.12)
    tip = noisy(simulate(hub, rate, duration), 0.01, rng)
    pos = noisy([hub(i / rate)[0] for i in range(len(tip))], 0.001, rng)
    with open(os.path.join(HERE, "move-then-decay.csv"), "w") as f:
        f.write(HEADER)
        f.write("# a quick 30 mm hub move, then free decay; 100 Hz, 1 % noise\n")
        f.write("# modes: 2.63 Hz zeta 0.008, 16.46 Hz zeta 0.012\n")
        f.write("t [s],hub_x [mm],tip [mm]\n")
        for i, (p, y) in enumerate(zip(pos, tip)):
            f.write(f"{i / rate:.3f},{1e3 * p:.5f},{1e3 * y:.5f}\n")


def decay_spreadsheet(rng):
    """Hub at rest, plucked tip, an accelerometer in g, a spreadsheet's CSV."""
    rate, duration = 500.0, 8.0
    q0 = [(0.004, 0.0), (-0.0004, 0.0)]
    defl = simulate(lambda t: (0.0, 0.0), rate, duration, sub=8, q0=q0)
    # absolute acceleration of the tip = the deflection's second derivative
    acc = [0.0] * len(defl)
    for i in range(1, len(defl) - 1):
        acc[i] = (defl[i + 1] - 2 * defl[i] + defl[i - 1]) * rate * rate
    acc[0], acc[-1] = acc[1], acc[-2]
    g = [a / 9.80665 + 0.012 for a in noisy(acc, 0.01, rng)]
    with open(os.path.join(HERE, "decay-accelerometer.csv"), "w", encoding="utf-8-sig", newline="") as f:
        f.write(HEADER.replace("\n", "\r\n"))
        f.write("# hub at rest, tip plucked; accelerometer in g with a 0.012 g offset; 500 Hz, 1 % noise\r\n")
        f.write("# modes: 2.63 Hz zeta 0.008, 16.46 Hz zeta 0.012\r\n")
        f.write("time [ms];tip_acc [g]\r\n")
        for i, a in enumerate(g):
            f.write(f"{1e3 * i / rate:.1f};{a:.6f}".replace(".", ",") + "\r\n")


def plucked_ruler():
    """A phone taped to a ruler's tip, the ruler plucked three times by
    hand: its own generator (seed 11), so the files above stay as they are.
    Each pluck a closed-form free decay of two modes, gravity on z, a
    phone's noise; 200 Hz, 24 s, as a phone app exports it."""
    rng = random.Random(11)
    rate, duration = 200.0, 24.0
    modes = [(5.1, 0.02, 1.0), (31.6, 0.015, -0.25)]
    plucks = [(2.0, 2.5), (9.0, 1.8), (16.5, 3.0)]
    with open(os.path.join(HERE, "plucked-ruler.csv"), "w") as f:
        f.write(HEADER)
        f.write("# a phone on a ruler's tip, plucked at 2.0, 9.0 and 16.5 s; 200 Hz, 0.01 m/s^2 noise\n")
        f.write("# modes: 5.1 Hz zeta 0.02, 31.6 Hz zeta 0.015\n")
        f.write("time [s],acc_z [m/s^2]\n")
        for i in range(int(duration * rate)):
            t = i / rate
            a = 9.81 + 0.01 * rng.gauss(0, 1)
            for at, amp in plucks:
                if t < at:
                    continue
                for fr, z, share in modes:
                    w = 2 * math.pi * fr
                    wd = w * math.sqrt(1 - z * z)
                    a += amp * share * math.exp(-z * w * (t - at)) * math.cos(wd * (t - at))
            f.write(f"{t:.3f},{a:.5f}\n")


if __name__ == "__main__":
    rng = random.Random(7)
    move_then_decay(rng)
    decay_spreadsheet(rng)
    plucked_ruler()
