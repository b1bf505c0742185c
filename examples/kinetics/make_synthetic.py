#!/usr/bin/env python3
"""Write sizes_synthetic.csv: SYNTHETIC size-vs-time data for beadmill fit.

The seed (Gudin, Kano, Saito) gives only the initial sizes of its gibbsite
sample (D10 39.55, D50 56.8, D90 83.79 um); its measured sizes during grinding
are shown in figures, not in the text. So this file is made up: sizes follow
Eq. 8, D = D_l + (D_0 - D_l) exp(-K_p t^0.25) (t in s), with the K_p chosen
below (rising with agitator speed, nearly independent of bead diameter, as the
seed reports), plus 1.5 % normal noise on every size after t = 0 (seeded, so
the file is reproducible). It exercises fit -> correlate -> predict; it says
nothing about real gibbsite.

Run: python3 examples/kinetics/make_synthetic.py > examples/kinetics/sizes_synthetic.csv
"""
import math
import random

D0 = {"D10": 39.55, "D50": 56.8, "D90": 83.79}          # um, the seed's initial sizes
DL = {"D10": 2.0, "D50": 4.5, "D90": 9.0}               # um, the limit the sizes approach
K_SCALE = {"D10": 0.95, "D50": 1.0, "D90": 1.05}        # K_p of each quantile / K_p of D50
K50 = {600: 0.10, 800: 0.14, 1000: 0.18, 1200: 0.22, 1800: 0.29, 2400: 0.36}  # s^-0.25, 2 mm
K_BEAD = {1.5: 1.03, 2.0: 1.0, 3.0: 0.97}               # a weak bead-size effect
CONDITIONS = [(2.0, n) for n in (600, 800, 1000, 1200, 1800, 2400)] + \
             [(d, n) for d in (1.5, 3.0) for n in (800, 1200, 1800, 2400)]
TIMES_MIN = [0, 1, 2, 5, 10, 20, 30, 60]
NOISE = 0.015

rng = random.Random(2026)
print("# SYNTHETIC DATA, NOT MEASUREMENTS: made by examples/kinetics/make_synthetic.py")
print("# from the seed's initial sizes (D10 39.55, D50 56.8, D90 83.79 um) with Eq. 8,")
print("# K_p rising with speed, and 1.5 % noise. Use it to learn beadmill fit/correlate/predict.")
print("condition,speed_rpm,bead_diameter_mm,time_min,D10_um,D50_um,D90_um")
for d, n in CONDITIONS:
    name = "%gmm-%drpm" % (d, n)
    for t in TIMES_MIN:
        row = []
        for q in ("D10", "D50", "D90"):
            k = K50[n] * K_BEAD[d] * K_SCALE[q]
            size = DL[q] + (D0[q] - DL[q]) * math.exp(-k * (60.0 * t) ** 0.25)
            if t > 0:
                size *= 1.0 + NOISE * rng.gauss(0.0, 1.0)
            row.append("%.2f" % size)
        print("%s,%d,%g,%g,%s" % (name, n, d, t, ",".join(row)))
