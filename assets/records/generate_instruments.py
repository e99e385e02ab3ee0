#!/usr/bin/env python3
"""Writes the synthetic instrument records in instruments/ (labelled
synthetic): each the closed-form free decay of one beam mode,
    a(t) = A e^(-zeta w t) cos(wd t + phi),  w = 2 pi f, wd = w sqrt(1 - zeta^2),
as the instrument of its family writes it, with seeded noise and the
family's quirks, and the faults real sensors add. This generator is
independent of beamlab: plain Python, its own random numbers, no
beamlab code. The truth of each file goes to manifest.json, which the
tests read. Run it from anywhere: python3 assets/records/generate_instruments.py
(the .stdata archive needs the zstd command)."""

import json
import math
import os
import random
import subprocess

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "instruments")
G = 9.80665
MANIFEST = []


def decay(t, f, zeta, amp, phi=0.3):
    w = 2 * math.pi * f
    wd = w * math.sqrt(1 - zeta * zeta)
    return amp * math.exp(-zeta * w * t) * math.cos(wd * t + phi)


def truth(name, f, zeta, note, **extra):
    MANIFEST.append(dict(file=name, freq_hz=f, damping_ratio=zeta, note=note, **extra))


LABEL = "SYNTHETIC: made by assets/records/generate_instruments.py, not a measurement"


def write(name, text):
    """Writes a record, its first line the label (a status line, '##', where
    the family writes those; a '#' comment elsewhere)."""
    nl = "\r\n" if "\r\n" in text else "\n"
    mark = "##" if text.startswith("##") else "#"
    with open(os.path.join(HERE, name), "w", newline="") as fh:
        fh.write(mark + " " + LABEL + nl + text)


def klipper_dump(rng):
    """A printer firmware's raw accelerometer dump: '##' status lines, a
    '#time,accel_x,accel_y,accel_z' header, mm/s^2, absolute times,
    gravity on z, the ADXL345's 3.83 mm/s^2 steps (0.39 mg) and noise."""
    f, zeta, rate = 41.3, 0.018, 3200.0
    lines = ["##status: ok", "##chip: adxl345 rate 3200", "#time,accel_x,accel_y,accel_z"]
    q = 3.83
    t0 = 1234.5678
    for k in range(int(0.8 * rate)):
        t = k / rate
        ax = decay(t, f, zeta, 5000.0) + rng.gauss(0, 20)
        ay = 0.1 * decay(t, f, zeta, 5000.0) + rng.gauss(0, 20)
        az = -G * 1000 + rng.gauss(0, 20)
        vals = [round(v / q) * q for v in (ax, ay, az)]
        lines.append("%.6f,%.3f,%.3f,%.3f" % (t0 + t, *vals))
    write("klipper-adxl345-dump.csv", "\n".join(lines) + "\n")
    truth("klipper-adxl345-dump.csv", f, zeta, "printer firmware dump", axis="accel_x",
          format="printer firmware accelerometer dump")


def stdata(rng):
    """The printer tuning plugin's archive: zstd-compressed JSON lines,
    one run a line; samples [t, x, y, z] in mm/s^2."""
    runs = [("tap_x", 52.0, 0.03, 0), ("tap_y", 37.4, 0.045, 1)]
    rate = 3200.0
    out = []
    for name, f, zeta, axis in runs:
        samples = []
        for k in range(int(0.6 * rate)):
            t = k / rate
            a = [rng.gauss(0, 15), rng.gauss(0, 15), -G * 1000 + rng.gauss(0, 15)]
            a[axis] += decay(t, f, zeta, 4000.0)
            samples.append([round(100.0 + t, 6)] + [round(v, 2) for v in a])
        out.append(json.dumps({"name": name, "samples": samples}))
        truth("shaketune-runs.stdata", f, zeta, "tuning plugin archive", run=name,
              format="printer tuning plugin archive (.stdata)")
    raw = os.path.join(HERE, "shaketune-runs.jsonl")
    with open(raw, "w") as fh:
        fh.write("\n".join(out) + "\n")
    subprocess.run(["zstd", "-q", "-f", "-19", raw, "-o",
                    os.path.join(HERE, "shaketune-runs.stdata")], check=True)
    os.remove(raw)


def phone_linear(rng):
    """A phone app's linear acceleration (gravity already taken out),
    quoted headers with units in parentheses, a jittered clock; the phone
    taped at an angle: the beam shakes it along 0.6 x + 0.8 y."""
    f, zeta, rate = 8.7, 0.012, 200.0
    lines = ['"Time (s)","Linear Acceleration x (m/s^2)","Linear Acceleration y (m/s^2)",'
             '"Linear Acceleration z (m/s^2)"']
    for k in range(int(6 * rate)):
        t = k / rate + rng.uniform(-0.0004, 0.0004)
        a = decay(t, f, zeta, 3.0)
        lines.append("%.5f,%.5f,%.5f,%.5f" % (
            t, 0.6 * a + rng.gauss(0, 0.01), 0.8 * a + rng.gauss(0, 0.01), rng.gauss(0, 0.01)))
    write("phone-linear-acceleration.csv", "\n".join(lines) + "\n")
    truth("phone-linear-acceleration.csv", f, zeta, "phone app, taped at an angle",
          direction=[0.6, 0.8, 0.0])


def phone_semicolon(rng):
    """A phone app exported through a spreadsheet: ';' separators, decimal
    commas, date-time stamps, accelerations in g (gFx) with gravity on z."""
    f, zeta, rate = 12.4, 0.02, 100.0
    lines = ['"time";"gFx";"gFy";"gFz"']
    for k in range(int(5 * rate)):
        t = k / rate
        sec = 55.4640 + t
        stamp = "2026-12-19 17:%02d:%07.4f" % (23 + int(sec // 60), sec % 60)
        vals = [rng.gauss(0, 0.002), decay(t, f, zeta, 0.4) + rng.gauss(0, 0.002),
                1.0 + rng.gauss(0, 0.002)]
        lines.append(";".join([stamp] + [("%.5f" % v).replace(".", ",") for v in vals]))
    write("phone-semicolon-g.csv", "\r\n".join(lines) + "\r\n")
    truth("phone-semicolon-g.csv", f, zeta, "phone export, ';', decimal commas, g", axis="gFy")


def phone_epoch(rng):
    """Epoch milliseconds beside a UTC string and an accuracy column; bare
    x, y, z in m/s^2 with gravity on z (the unit told by gravity)."""
    f, zeta, rate = 15.2, 0.008, 100.0
    lines = ["timestamp,utc,accuracy,x,y,z"]
    e0 = 1766165035464
    for k in range(int(5 * rate)):
        t = k / rate
        ms = e0 + 10 * k
        utc = "2026-12-19T17:23:%06.3fZ" % (55.464 + t) if 55.464 + t < 60 else \
              "2026-12-19T17:24:%06.3fZ" % (55.464 + t - 60)
        x = decay(t, f, zeta, 2.0) + rng.gauss(0, 0.02)
        lines.append("%d,%s,3,%.4f,%.4f,%.4f" % (ms, utc, x, rng.gauss(0, 0.02),
                                                   G + rng.gauss(0, 0.02)))
    write("phone-epoch-ms.csv", "\n".join(lines) + "\n")
    truth("phone-epoch-ms.csv", f, zeta, "phone export, epoch ms beside UTC", axis="x")


def usb_logger(rng):
    """A USB IMU logger: '#' metadata with the data rate and range, a
    sample counter, accelerations in g, gyro columns beside them."""
    f, zeta, rate = 23.5, 0.015, 400.0
    lines = ["# logger: IMU-6 v2.1", "# data rate: 400 Hz", "# range: +-4 g, 500 dps",
             "sample,ax,ay,az,gx,gy,gz"]
    for k in range(int(4 * rate)):
        t = k / rate
        a = decay(t, f, zeta, 0.5)
        gyro = 40.0 * decay(t, f, zeta, 1.0, phi=1.1)
        lines.append("%d,%.5f,%.5f,%.5f,%.3f,%.3f,%.3f" % (
            k, rng.gauss(0, 0.001), a + rng.gauss(0, 0.001), 1 + rng.gauss(0, 0.001),
            gyro, rng.gauss(0, 0.2), rng.gauss(0, 0.2)))
    write("usb-imu-logger.csv", "\n".join(lines) + "\n")
    truth("usb-imu-logger.csv", f, zeta, "USB IMU logger, counter and rate metadata", axis="ay")


def rrf_m956(rng):
    """The printer firmware RepRapFirmware's M956 file: a 'Sample,X,Y,Z'
    header, each row a sample number and the axes in g to three decimals
    (a 10-bit LIS3DH's 4 mg steps, quantised), the first sample dropped as
    the firmware drops it, and the trailer 'Rate 1344, overflows 0', the
    only place the rate is written."""
    f, zeta, rate = 27.2, 0.012, 1344.0
    lines = ["Sample,X,Y,Z"]
    q = 0.004
    for k in range(int(3 * rate)):
        t = (k + 1) / rate
        ax = decay(t, f, zeta, 0.9) + rng.gauss(0, 0.003)
        ay = 0.15 * decay(t, f, zeta, 0.9) + rng.gauss(0, 0.003)
        az = 1.0 + rng.gauss(0, 0.003)
        vals = [round(v / q) * q for v in (ax, ay, az)]
        lines.append("%d,%.3f,%.3f,%.3f" % (k, *vals))
    lines.append("Rate 1344, overflows 0")
    write("rrf-m956.csv", "\n".join(lines) + "\n")
    truth("rrf-m956.csv", f, zeta, "RepRapFirmware M956, rate in the trailer", axis="X",
          format="RepRapFirmware accelerometer file (M956)")


def phone_rows(rng, f, zeta, rate, seconds, amp, extra=lambda t: 0.0):
    """(t, x, y, z) of a phone lying flat, the beam along x."""
    rows = []
    for k in range(int(seconds * rate)):
        t = k / rate
        x = decay(t, f, zeta, amp) + extra(t) + rng.gauss(0, 0.01)
        rows.append([t, x, rng.gauss(0, 0.01), G + rng.gauss(0, 0.01)])
    return rows


HEAD = "t [s],acc_x [m/s^2],acc_y [m/s^2],acc_z [m/s^2]"


def fmt(rows):
    return "\n".join(HEAD.split("\n") + ["%.5f,%.5f,%.5f,%.5f" % tuple(r) for r in rows]) + "\n"


def faults(rng):
    # saturation: the first 0.6 s past a +-2 g sensor's range
    f, zeta = 9.5, 0.025
    rows = phone_rows(rng, f, zeta, 200.0, 6.0, 60.0)
    rail = 2 * G
    for r in rows:
        r[1] = max(-rail, min(rail, r[1]))
    write("fault-saturation.csv", fmt(rows))
    truth("fault-saturation.csv", f, zeta, "first cycles clipped at +-2 g", expect="saturation")

    # missed reads: isolated empty cells, NaN, '-', 'n/a'
    f, zeta = 11.0, 0.02
    rows = phone_rows(rng, f, zeta, 200.0, 5.0, 3.0)
    text = fmt(rows).split("\n")
    for k in range(40, len(rows) - 40, 97):
        cells = text[k].split(",")
        cells[1] = ["", "NaN", "-", "n/a"][k % 4]
        text[k] = ",".join(cells)
    write("fault-missed-reads.csv", "\n".join(text))
    truth("fault-missed-reads.csv", f, zeta, "missed reads", expect="missed")

    # timestamps written twice and rows a step out of order
    f, zeta = 13.0, 0.015
    rows = phone_rows(rng, f, zeta, 200.0, 5.0, 3.0)
    text = fmt(rows).split("\n")
    for k in range(50, len(rows) - 50, 151):
        text[k], text[k + 1] = text[k + 1], text[k]
    for k in range(120, len(rows) - 50, 233):
        text.insert(k, text[k])
    write("fault-timestamps.csv", "\n".join(text))
    truth("fault-timestamps.csv", f, zeta, "duplicated and out-of-order stamps", expect="order")

    # a re-zeroed sensor: the offset steps by 0.8 m/s^2 at 2.5 s
    f, zeta = 7.5, 0.02
    rows = phone_rows(rng, f, zeta, 200.0, 6.0, 3.0, lambda t: 0.8 if t >= 2.5 else 0.0)
    write("fault-offset-step.csv", fmt(rows))
    truth("fault-offset-step.csv", f, zeta, "offset step at 2.5 s", expect="offset", step_s=2.5)

    # mains hum: a 50 Hz line through the whole record
    f, zeta = 14.0, 0.02
    rows = phone_rows(rng, f, zeta, 500.0, 4.0, 3.0,
                      lambda t: 0.15 * math.sin(2 * math.pi * 50.0 * t + 0.4))
    write("fault-mains-hum.csv", fmt(rows))
    truth("fault-mains-hum.csv", f, zeta, "50 Hz mains line", expect="line", line_hz=50.0)

    # coarse quantisation and drift, already tolerated
    f, zeta = 10.0, 0.02
    rows = phone_rows(rng, f, zeta, 200.0, 5.0, 3.0, lambda t: 0.05 * t)
    for r in rows:
        r[1] = round(r[1] / 0.1) * 0.1
    write("fault-quantised-drift.csv", fmt(rows))
    truth("fault-quantised-drift.csv", f, zeta, "0.1 m/s^2 steps and a drift")


def main():
    os.makedirs(HERE, exist_ok=True)
    rng = random.Random(20261220)
    klipper_dump(rng)
    stdata(rng)
    phone_linear(rng)
    phone_semicolon(rng)
    phone_epoch(rng)
    usb_logger(rng)
    faults(rng)
    rrf_m956(random.Random(956))
    with open(os.path.join(HERE, "manifest.json"), "w") as fh:
        json.dump({"synthetic": True, "generator": "assets/records/generate_instruments.py",
                   "records": MANIFEST}, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
