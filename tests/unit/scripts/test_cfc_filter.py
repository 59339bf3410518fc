#!/usr/bin/python3
"""scripts/cfc_filter.py against closed forms: the gain of pure sines against the J211-1 definition of
CFC 180 (3 dB down at 300 Hz, within the +0.5/-1 dB corridor up to 180 Hz) and against the analytic
response of the pre-warped 2-pole Butterworth run twice; no phase shift; unit gain at DC; the CLI's
raw and filtered columns. Usage: test_cfc_filter.py SCRIPTS_DIR WORK_DIR"""
import csv
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, sys.argv[1])
WORK = sys.argv[2]
import cfc_filter as cf  # noqa: E402

FS = 20000.0  # Hz: J211 asks >= 10 x CFC; the pre-warping then moves the 3 dB point by < 0.1 %


def sine_gain(f, cfc=180.0, fs=FS, seconds=1.0):
    """Amplitude of the filtered unit sine over the middle half of the record (edges excluded)."""
    t = np.arange(int(seconds * fs)) / fs
    y = np.sin(2 * np.pi * f * t)
    yf = cf.cfc_filter(y, fs, cfc)
    mid = slice(len(t) // 4, 3 * len(t) // 4)
    # least-squares fit of a sin + b cos over the middle: gain and phase
    A = np.column_stack([np.sin(2 * np.pi * f * t[mid]), np.cos(2 * np.pi * f * t[mid])])
    (a, b), *_ = np.linalg.lstsq(A, yf[mid], rcond=None)
    return np.hypot(a, b), np.arctan2(b, a)


class CfcFilter(unittest.TestCase):
    def test_three_db_at_300_hz(self):
        # J211-1: CFC 180 is 3 dB down (gain 1/sqrt 2) at F_N = 300 Hz
        g, _ = sine_gain(300.0)
        self.assertAlmostEqual(g, 1 / np.sqrt(2), delta=0.01 / np.sqrt(2))

    def test_corridor_below_cfc(self):
        # J211-1 corridor: within +0.5 / -1 dB from 0.1 Hz to F_H = CFC
        for f in (10.0, 60.0, 120.0, 180.0):
            g, _ = sine_gain(f)
            db = 20 * np.log10(g)
            self.assertLessEqual(db, 0.5, f)
            self.assertGreaterEqual(db, -1.0, f)

    def test_gain_against_closed_form(self):
        # |H|^2 of the bilinear Butterworth pre-warped at 2.0775 CFC (two passes)
        for f in (50.0, 150.0, 300.0, 600.0, 1000.0):
            g, _ = sine_gain(f)
            self.assertAlmostEqual(g, float(cf.phaseless_gain(f, FS)), delta=2e-3, msg=f)

    def test_phaseless(self):
        for f in (100.0, 300.0, 500.0):
            _, phase = sine_gain(f)
            self.assertLess(abs(phase), 1e-3, f)

    def test_dc_and_nyquist_guard(self):
        yf = cf.cfc_filter(np.full(4000, 3.5), FS)
        self.assertTrue(np.allclose(yf, 3.5, rtol=1e-9))
        with self.assertRaises(ValueError):
            cf.cfc_filter(np.zeros(100), 500.0)  # 2.0775 x 180 Hz is above 250 Hz

    def test_cli_columns(self):
        os.makedirs(WORK, exist_ok=True)
        hist = os.path.join(WORK, "history.csv")
        t = np.arange(4000) / FS
        acc = np.sin(2 * np.pi * 50 * t) + 0.5 * np.sin(2 * np.pi * 2000 * t)
        with open(hist, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["t [s]", "trolley_az [m/s^2]"])
            for row in zip(t, acc):
                w.writerow(row)
        out = os.path.join(WORK, "filtered.csv")
        png = os.path.join(WORK, "filtered.png")
        self.assertEqual(cf.main([hist, "--column", "trolley_az", "--out", out, "--png", png]), 0)
        self.assertTrue(os.path.getsize(png) > 0)
        with open(out) as fh:
            rows = list(csv.reader(fh))
        self.assertEqual(rows[0], ["t [s]", "trolley_az [m/s^2]", "trolley_az_cfc180 [m/s^2]"])
        data = np.array([[float(v) for v in r] for r in rows[1:]])
        mid = slice(1000, 3000)
        # the 2 kHz part is removed (closed-form gain 4e-4), the 50 Hz part kept (gain 0.99997)
        expect = float(cf.phaseless_gain(50.0, FS)) * np.sin(2 * np.pi * 50 * t[mid])
        self.assertLess(np.max(np.abs(data[mid, 2] - expect)), 2e-3)
        self.assertLess(np.max(np.abs(data[:, 1] - acc)), 1e-8)
        self.assertEqual(cf.main([hist, "--column", "nope", "--out", out, "--png", png]), 2)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
