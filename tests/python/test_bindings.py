"""import ctvdb: the Scan, the pores and render against the CLI and the raw files."""
from __future__ import annotations

import csv
import json
import os
import re
import signal
import subprocess
import sys
import threading
import unittest

import numpy as np

import ctvdb
from support import TempDirTest, assert_not_blank, phantom, run, shared


class ScanTest(TempDirTest):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.path = phantom(cls.tmp, "part", dims=(72, 64, 56), seed=3)
        cls.raw = np.fromfile(cls.path[:-4] + ".raw", dtype="<u2").reshape(56, 64, 72)
        cls.scan = ctvdb.open(cls.path, no_cache=True)

    def test_version_is_the_clis(self):
        self.assertEqual(run("--version").stdout.split()[-1], ctvdb.__version__)

    def test_info_is_info_json(self):
        cli = json.loads(run("info", self.path, "--json", "--no-cache").stdout)
        self.assertEqual(self.scan.info, cli)
        self.assertEqual(self.scan.dims, (72, 64, 56))
        self.assertEqual(self.scan.shape, (56, 64, 72))
        self.assertEqual(np.dtype(self.scan.dtype), np.uint16)

    def test_window_is_the_raw_files_voxels(self):
        np.testing.assert_array_equal(self.scan.window(0, 0, 0, 72, 64, 56), self.raw)
        w = self.scan.window(3, 5, 7, 40, 33, 51)
        self.assertEqual(w.shape, (44, 28, 37))
        np.testing.assert_array_equal(w, self.raw[7:51, 5:33, 3:40])

    def test_slices_are_the_raw_files(self):
        np.testing.assert_array_equal(self.scan.slice("z", 20), self.raw[20])
        np.testing.assert_array_equal(self.scan.slice("y", 9), self.raw[:, 9, :])
        np.testing.assert_array_equal(self.scan.slice(0, 71), self.raw[:, :, 71])
        with self.assertRaises(IndexError):
            self.scan.slice("z", 56)
        with self.assertRaises(IndexError):
            self.scan.window(0, 0, 0, 73, 10, 10)
        with self.assertRaises(ValueError):
            self.scan.slice("w", 0)

    def test_crop_downsample_and_overrides_are_applied_while_reading(self):
        c = ctvdb.open(self.path, crop=(3, 5, 7, 40, 33, 51), no_cache=True)  # inclusive, as --crop
        self.assertEqual(c.dims, (38, 29, 45))
        np.testing.assert_array_equal(c.window(0, 0, 0, *c.dims), self.raw[7:52, 5:34, 3:41])
        self.assertEqual(json.loads(run("info", self.path, "--crop", 3, 5, 7, 40, 33, 51, "--json").stdout)["dims"],
                         list(c.dims))
        d = ctvdb.open(self.path, downsample=4, no_cache=True)
        sums = self.raw.reshape(14, 4, 16, 4, 18, 4).astype(np.int64).sum(axis=(1, 3, 5))
        np.testing.assert_array_equal(d.window(0, 0, 0, *d.dims), (sums + 32) // 64)  # the mean, half up
        self.assertEqual(d.spacing, tuple(4 * s for s in self.scan.spacing))
        o = ctvdb.open(self.path, spacing=(0.5, 0.5, 2), origin=(1, 2, 3), no_cache=True)
        self.assertEqual(o.spacing, (0.5, 0.5, 2.0))
        self.assertEqual(o.info["origin"], [1.0, 2.0, 3.0])
        org, sp = self.scan.info["origin"], self.scan.spacing
        lo = [org[a] + (n - 0.25) * sp[a] for a, n in enumerate((3, 5, 7))]
        hi = [org[a] + (n + 0.25) * sp[a] for a, n in enumerate((40, 33, 51))]
        w = ctvdb.open(self.path, crop_world=lo + hi, no_cache=True)  # the same voxels as the crop above
        self.assertEqual(w.dims, c.dims)
        np.testing.assert_array_equal(w.window(0, 0, 0, *w.dims), c.window(0, 0, 0, *c.dims))
        for bad in ({"crop": (1, 2, 3)}, {"crop_world": (0, 0, 0)}, {"downsample": 0}, {"origin": (1, 2)},
                    {"crop": (0, 0, 0, 5, 5, 5), "crop_world": (0, 0, 0, 1, 1, 1)}, {"endian": "middle"}):
            with self.assertRaises(ValueError, msg=str(bad)):
                ctvdb.open(self.path, no_cache=True, **bad)
        with self.assertRaises(ctvdb.InputError):  # outside the scan: the reader's message
            ctvdb.open(self.path, crop=(0, 0, 0, 500, 10, 10), no_cache=True)

    def test_out_of_core_gives_the_same_voxels_and_pores(self):
        # Taller than the class's scan, so that 1 MB holds some of its block layers, not all.
        path = phantom(self.tmp, "tall", dims=(72, 64, 112), seed=3)
        raw = np.fromfile(path[:-4] + ".raw", dtype="<u2").reshape(112, 64, 72)
        scan = ctvdb.open(path, no_cache=True)
        chunked = ctvdb.open(path, no_cache=True, memory_budget_mb=1)
        self.assertFalse(chunked.in_memory)
        self.assertIn("out of core", chunked.note)
        np.testing.assert_array_equal(chunked.window(0, 0, 0, 72, 64, 112), raw)
        np.testing.assert_array_equal(chunked.window(2, 3, 5, 70, 60, 100), raw[5:100, 3:60, 2:70])
        np.testing.assert_array_equal(chunked.slice("x", 30), raw[:, :, 30])
        self.assertIsNone(chunked.info["leaves"])
        self.assertEqual(chunked.content_hash, scan.content_hash)
        whole = ctvdb.find_pores(scan).table
        self.assertGreater(len(whole), 0)
        self.assertTrue(ctvdb.find_pores(chunked).table.equals(whole))

    def test_int16_scan_keeps_its_type_and_values(self):
        path = shared("headsq_64x64x93_int16.raw")
        scan = ctvdb.open(path, no_cache=True, spacing=(3.2, 3.2, 1.5))
        raw = np.fromfile(path, dtype="<i2").reshape(93, 64, 64)
        window = scan.window(0, 0, 0, 64, 64, 93)
        self.assertEqual(window.dtype, np.int16)
        np.testing.assert_array_equal(window, raw)
        self.assertEqual(scan.spacing, (3.2, 3.2, 1.5))

    def test_histograms_are_the_clis(self):
        prefix = os.path.join(self.tmp, "hist")
        run("histogram", self.path, "--out", prefix, "--no-cache")
        h = self.scan.histograms()
        with open(prefix + "_1d.csv") as f:
            rows = list(csv.DictReader(f))
        np.testing.assert_array_equal(h["density"], [int(r["count"]) for r in rows])
        np.testing.assert_allclose(h["density_edges"][:-1], [float(r["low"]) for r in rows], rtol=1e-6)
        two_d = np.loadtxt(prefix + "_2d.csv", delimiter=",", dtype=np.uint64)
        np.testing.assert_array_equal(h["density_gradient"], two_d)
        self.assertEqual(h["density"].dtype, np.uint64)
        self.assertEqual(int(h["density"].sum()), 72 * 64 * 56)

    def test_bad_input_is_an_input_error_with_the_clis_message(self):
        missing = os.path.join(self.tmp, "missing.mhd")
        with self.assertRaises(ctvdb.InputError) as caught:
            ctvdb.open(missing)
        self.assertIsInstance(caught.exception, ValueError)
        self.assertEqual(caught.exception.file, missing)
        cli = run("info", missing, check=False)
        self.assertEqual(cli.returncode, 2)
        self.assertIn(f"error: {caught.exception}", cli.stderr)
        self.assertTrue(str(caught.exception).startswith(missing + ": "))
        with self.assertRaises(ValueError):
            ctvdb.open(self.path, dims=(1, 2))

    def test_progress_is_called_on_the_calling_thread(self):
        calls = []
        scan = ctvdb.open(self.path, no_cache=True)
        scan.histograms(progress=lambda stage, percent: calls.append((stage, percent, threading.get_ident())))
        self.assertTrue(calls)
        self.assertTrue(all(isinstance(s, str) and -1 <= p <= 100 for s, p, _ in calls))
        self.assertEqual({t for _, _, t in calls}, {threading.get_ident()})

    def test_results_do_not_depend_on_the_thread_count(self):
        ctvdb.set_threads(1)
        try:
            one = ctvdb.open(self.path, no_cache=True).histograms()
        finally:
            ctvdb.set_threads(0)
        np.testing.assert_array_equal(one["density_gradient"], self.scan.histograms()["density_gradient"])

    def test_repr_html_has_the_info_and_a_thumbnail(self):
        page = self.scan._repr_html_()
        self.assertIn("<table>", page)
        self.assertIn("72 × 64 × 56", page)
        self.assertRegex(page, r"src='data:image/png;base64,[A-Za-z0-9+/=]{100,}'")


class PoresTest(TempDirTest):
    """The held-out real scan (walnut, never used to tune pore detection) against the CLI."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.path = shared("walnut_128x96x114_uint16.raw")
        cls.csv = os.path.join(cls.tmp, "cli.csv")
        cls.vdb = os.path.join(cls.tmp, "cli.vdb")
        cls.json = os.path.join(cls.tmp, "cli.json")
        run("pores", cls.path, "--csv", cls.csv, "--vdb", cls.vdb, "--json", cls.json, "--no-cache")
        cls.scan = ctvdb.open(cls.path, no_cache=True)
        cls.pores = ctvdb.find_pores(cls.scan)

    def test_table_has_the_csvs_columns_rows_and_ids(self):
        with open(self.csv) as f:
            header = f.readline().strip().split(",")
        cli = np.loadtxt(self.csv, delimiter=",", skiprows=1, ndmin=2)
        table = self.pores.table
        self.assertEqual(list(table.columns), header)
        self.assertEqual(list(table.columns), ctvdb.pore_columns())
        self.assertGreater(len(table), 0)
        self.assertEqual(len(table), cli.shape[0])
        np.testing.assert_array_equal(table["id"].to_numpy(), cli[:, 0].astype(np.int64))
        np.testing.assert_allclose(table.to_numpy(dtype=np.float64), cli, rtol=2e-6, atol=1e-9)
        self.assertEqual(table["id"].dtype, np.int64)

    def test_exports_are_the_clis(self):
        out = os.path.join(self.tmp, "py.csv")
        self.pores.to_csv(out)
        with open(out) as a, open(self.csv) as b:
            self.assertEqual(a.read(), b.read())
        out_json = os.path.join(self.tmp, "py.json")
        self.pores.to_json(out_json)
        with open(out_json) as a, open(self.json) as b:
            self.assertEqual(json.load(a), json.load(b))
        with open(self.json) as f:
            cli = json.load(f)
        settings = self.pores.settings
        self.assertEqual({k: settings[k] for k in cli["settings"]}, cli["settings"])
        self.assertEqual(settings["significance"], cli["significance"])
        self.assertEqual(self.pores.summary["porosity"], cli["porosity"])

    def test_labels_are_the_vdbs_pore_ids(self):
        import pyopenvdb

        grid = pyopenvdb.read(self.vdb, "pore_id")
        x, y, z = self.scan.dims
        dense = np.zeros((x, y, z), dtype=np.float32)
        grid.copyToArray(dense, ijk=(0, 0, 0))
        labels = self.pores.labels()
        self.assertEqual(labels.shape, (z, y, x))
        np.testing.assert_array_equal(labels, dense.transpose(2, 1, 0).astype(np.int32))
        self.assertEqual(set(np.unique(labels)) - {0}, set(self.pores.table["id"]))
        window = (10, 20, 30, 90, 70, 100)
        np.testing.assert_array_equal(self.pores.labels(window), labels[30:100, 20:70, 10:90])

    def test_render_is_the_clis_frame(self):
        png = os.path.join(self.tmp, "cli.png")
        run("render", self.path, "--size", 160, 120, "--out", png, "--no-cache")
        from matplotlib.image import imread

        image = ctvdb.render(self.scan, size=(160, 120))
        self.assertEqual(image.shape, (120, 160, 4))
        self.assertEqual(image.dtype, np.uint8)
        assert_not_blank(self, image)
        cli = np.round(imread(png) * 255).astype(np.uint8)
        np.testing.assert_array_equal(image[..., :3], cli[..., :3])

    def test_bad_settings_are_value_errors(self):
        with self.assertRaises(ValueError):
            ctvdb.find_pores(self.scan, connectivity=8)
        with self.assertRaises(ValueError):
            ctvdb.find_pores(self.scan, min_pore_voxels=10, max_pore_voxels=5)
        with self.assertRaises(ctvdb.InputError):
            ctvdb.find_pores(self.scan, regions=os.path.join(self.tmp, "missing.json"))


class RenderTest(TempDirTest):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.scan = ctvdb.open(phantom(cls.tmp, "part", dims=(64, 64, 64), seed=4), no_cache=True)
        cls.pores = ctvdb.find_pores(cls.scan)

    def test_render_fs_colours_the_pores_red(self):
        image = ctvdb.render(self.scan, mode="fs", tf="part-translucent", tf2d=ctvdb.PORES_TF2D, size=(128, 96),
                             pores=self.pores, background=(1, 1, 1, 1))
        self.assertEqual(image.shape, (96, 128, 4))
        rgb = image[..., :3].astype(int)
        self.assertGreater(int((rgb[..., 0] > rgb[..., 2] + 60).sum()), 20, "no pore is coloured")
        self.assertGreater(len(self.pores), 0)
        dvr = ctvdb.render(self.scan, mode="dvr", size=(128, 96), camera=(60, 10, 1.2))
        assert_not_blank(self, dvr)
        with self.assertRaises(ValueError):
            ctvdb.render(self.scan, mode="dvr", pores=self.pores)
        with self.assertRaises(ValueError):
            ctvdb.render(self.scan, mode="fs")
        with self.assertRaises(ValueError):
            ctvdb.render(self.scan, size=(0, 10))

    def test_precomputed_gradients_give_the_central_image(self):
        central = ctvdb.render(self.scan, mode="dvr-shaded", size=(96, 80))
        precomputed = ctvdb.render(self.scan, mode="dvr-shaded", size=(96, 80), gradient="precomputed")
        assert_not_blank(self, precomputed)
        self.assertLessEqual(int(np.abs(central.astype(int) - precomputed.astype(int)).max()), 2)
        with self.assertRaises(ValueError):
            ctvdb.render(self.scan, gradient="prewitt")


class CancelTest(TempDirTest):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.path = phantom(cls.tmp, "big", dims=(128, 128, 128), seed=5)

    def test_an_exception_in_progress_cancels_and_propagates(self):
        scan = ctvdb.open(self.path, no_cache=True)

        def stop(stage, percent):
            raise KeyboardInterrupt

        with self.assertRaises(KeyboardInterrupt):
            ctvdb.find_pores(scan, progress=stop)
        pores = ctvdb.find_pores(scan)  # the scan is still usable
        self.assertGreater(len(pores), 0)

    def test_ctrl_c_cancels_a_long_call_and_the_script_goes_no_further(self):
        # A render of over a second is stopped: a thread of the child presses Ctrl-C
        # (SIGINT to its own process) 0.1 s after the render's first progress report, while the
        # main thread waits in the native call without the GIL. The KeyboardInterrupt must come
        # from inside the call, the call must end long before the same render run to its end (the
        # two timed side by side in the child), and the script's next line must never run.
        out = os.path.join(self.tmp, "cancelled")
        os.makedirs(out)
        script = (
            "import ctvdb, os, signal, threading, time\n"
            f"scan = ctvdb.open({self.path!r}, no_cache=True)\n"
            "frame = dict(mode='dvr-shaded', size=(2048, 2048), step=0.25)\n"
            "def timed():\n"
            "    t0 = time.perf_counter()\n"
            "    ctvdb.render(scan, **frame)\n"
            "    return time.perf_counter() - t0\n"
            "whole = timed()\n"
            "if whole < 1.0:  # a faster machine: finer steps, for a frame of over a second\n"
            "    frame['step'] *= max(whole, 0.05) / 1.2\n"
            "    whole = timed()\n"
            "started = threading.Event()\n"
            "def ctrl_c():\n"
            "    started.wait()\n"
            "    time.sleep(0.1)\n"
            "    os.kill(os.getpid(), signal.SIGINT)\n"
            "threading.Thread(target=ctrl_c, daemon=True).start()\n"
            "t0 = time.perf_counter()\n"
            "try:\n"
            "    ctvdb.render(scan, **frame, progress=lambda stage, percent: started.set())\n"
            "finally:\n"
            "    print(f'whole {whole:.3f} cancelled {time.perf_counter() - t0:.3f}', flush=True)\n"
            f"open({os.path.join(out, 'finished')!r}, 'w').close()\n")
        p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                           env=dict(os.environ, CTVDB_QUIET="1"))
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("KeyboardInterrupt", p.stderr)
        self.assertIn("_ctvdb.render(", p.stderr)  # raised inside the native call
        whole, cancelled = (float(v) for v in re.fullmatch(r"whole (\S+) cancelled (\S+)\n", p.stdout).groups())
        self.assertLess(cancelled, 0.5 * whole, p.stdout)  # stopped within a band, not after the frame
        self.assertEqual(os.listdir(out), [])

if __name__ == "__main__":
    unittest.main()
