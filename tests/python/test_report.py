"""ctvdb report: the HTML rendered by headless Chromium, the PDF through pdftoppm, the verdict
and its exit code."""
from __future__ import annotations

import base64
import glob
import io
import json
import os
import re
import shutil
import subprocess

import numpy as np
from matplotlib.image import imread

import ctvdb
from support import TempDirTest, assert_not_blank, phantom, run

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync"]


def near(image: np.ndarray, colour, tolerance: int = 14) -> int:
    """Pixels within ``tolerance`` of an RGB colour (0-255)."""
    a = np.round(image[..., :3] * 255 if image.dtype != np.uint8 else image[..., :3]).astype(int)
    return int((np.abs(a - np.array(colour)).max(axis=-1) <= tolerance).sum())


class ReportTest(TempDirTest):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.path = phantom(cls.tmp, "sample", dims=(64, 64, 64), seed=2)
        cls.out = os.path.join(cls.tmp, "report")
        cls.result = run("report", cls.path, "--out", cls.out, "--top", 6)
        with open(os.path.join(cls.out, "report.html")) as f:
            cls.html = f.read()
        with open(os.path.join(cls.out, "report.json")) as f:
            cls.json = json.load(f)

    def test_writes_html_pdf_json_and_passes_without_criteria(self):
        for name in ("report.html", "report.pdf", "report.json"):
            self.assertGreater(os.path.getsize(os.path.join(self.out, name)), 100, name)
        self.assertEqual(self.json["verdict"], "NONE")
        self.assertEqual(sorted(os.listdir(self.out)), ["report.html", "report.json", "report.pdf"])

    def test_figures_are_the_scans(self):
        scan = ctvdb.open(self.path, no_cache=True)
        pores = ctvdb.find_pores(scan)
        self.assertEqual(self.json["pore_count"], len(pores))
        self.assertGreater(len(pores), 0)
        self.assertEqual(self.json["content_hash"], scan.content_hash)
        self.assertAlmostEqual(self.json["porosity_percent"], pores.porosity_percent, places=9)
        self.assertAlmostEqual(self.json["largest_pore_diameter"], float(pores.table["equivalent_diameter"].max()))
        self.assertIn(scan.content_hash, self.html)
        self.assertIn(f"ctvdb {ctvdb.__version__}", self.html)

    def test_html_is_self_contained_with_every_figure(self):
        self.assertIsNone(re.search(r"(src|href)\s*=\s*['\"](?!data:|#)", self.html), "a link outside the file")
        self.assertNotIn("http://", self.html.replace("http://www.w3.org", ""))
        images = dict(re.findall(r"<img[^>]*id=\"([\w-]+)\"[^>]*src=\"data:image/png;base64,([^\"]+)\"", self.html))
        for name in ("histogram", "distribution", "overview"):
            self.assertIn(name, images)
        crops = [k for k in images if k.startswith("crop-")]
        self.assertEqual(len(crops), min(6, self.json["pore_count"]))
        for name, data in images.items():
            assert_not_blank(self, imread(io.BytesIO(base64.b64decode(data)), format="png"), min_colours=8)

    def test_chromium_renders_the_report(self):
        shot = os.path.join(self.tmp, "report.png")
        profile = os.path.join(self.tmp, "chromium-profile")
        chromium = shutil.which("chromium")
        self.assertIsNotNone(chromium, "chromium is not installed (Debian package chromium)")
        subprocess.run([chromium, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", f"--screenshot={shot}",
                        "--window-size=1100,6000", "--hide-scrollbars",
                        "file://" + os.path.join(self.out, "report.html")],
                       capture_output=True, timeout=180, check=True)
        image = imread(shot)
        self.assertEqual(image.shape[:2], (6000, 1100))
        assert_not_blank(self, image)
        self.assertGreater(near(image, (0x8a, 0xa4, 0xc8)), 2000, "no histogram")
        self.assertGreater(near(image, (0xe0, 0xa0, 0x40)), 100, "no size distribution")
        self.assertGreater(near(image, (0xff, 0x20, 0x20), 40), 50, "no pore outline")

    def test_pdf_turns_into_pages(self):
        prefix = os.path.join(self.tmp, "page")
        subprocess.run(["pdftoppm", "-r", "40", "-png", os.path.join(self.out, "report.pdf"), prefix], check=True,
                       timeout=120)
        pages = sorted(glob.glob(prefix + "*.png"))
        self.assertGreaterEqual(len(pages), 2)
        for page in pages:
            assert_not_blank(self, imread(page), min_std=2, min_colours=8)

    def test_criteria_the_sample_fails_exit_4(self):
        criteria = os.path.join(self.tmp, "strict.json")
        with open(criteria, "w") as f:
            json.dump({"name": "strict", "regions": {"part": {"max_pore_diameter": 0.01, "max_porosity_percent": 50}}}, f)
        out = os.path.join(self.tmp, "strict")
        p = run("report", self.path, "--out", out, "--criteria", criteria, "--top", 2, check=False)
        self.assertEqual(p.returncode, 4, p.stderr)
        with open(os.path.join(out, "report.json")) as f:
            result = json.load(f)
        self.assertEqual(result["verdict"], "FAIL")
        self.assertEqual([c["passed"] for c in result["criteria"][0]["checks"]], [False, True])
        with open(os.path.join(out, "report.html")) as f:
            self.assertIn('id="verdict">FAIL<', f.read())

    def test_regions_and_criteria_the_sample_passes_exit_0(self):
        regions = os.path.join(self.tmp, "regions.json")
        with open(regions, "w") as f:
            json.dump({"regions": [{"name": "lower", "box": [0, 0, 0, 63, 63, 31]},
                                   {"name": "upper", "box": [0, 0, 32, 63, 63, 63]}]}, f)
        criteria = os.path.join(self.tmp, "loose.json")
        with open(criteria, "w") as f:
            json.dump({"regions": {"part": {"max_porosity_percent": 90}, "upper": {"max_pore_diameter": 1e6},
                                   "lower": {"min_distance_to_surface": 0}}}, f)
        out = os.path.join(self.tmp, "loose")
        p = run("report", self.path, "--out", out, "--regions", regions, "--criteria", criteria, "--top", 2, check=False)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "report.json")) as f:
            result = json.load(f)
        self.assertEqual(result["verdict"], "PASS")
        self.assertEqual([r["name"] for r in result["regions"]], ["lower", "upper"])
        self.assertEqual(sum(r["pore_count"] for r in result["regions"]), result["pore_count"])

    def test_bad_input_exit_2_and_nothing_written(self):
        out = os.path.join(self.tmp, "bad")
        missing = os.path.join(self.tmp, "missing.json")
        p = run("report", self.path, "--out", out, "--criteria", missing, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn(f"error: {missing}: ", p.stderr)
        bad = os.path.join(self.tmp, "bad.json")
        with open(bad, "w") as f:
            json.dump({"regions": {"flange": {"max_pore_diameter": 1}}}, f)
        p = run("report", self.path, "--out", out, "--criteria", bad, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn(f'error: {bad}: region "flange"', p.stderr)
        p = run("report", os.path.join(self.tmp, "missing.mhd"), "--out", out, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertRegex(p.stderr, r"error: .*missing\.mhd: ")
        self.assertFalse(os.path.exists(os.path.join(out, "report.html")))

    def test_help_lists_every_option(self):
        p = run("report", "--help")
        for option in ("--out", "--criteria", "--regions", "--top", "--memory-budget-mb", "--min-pore-voxels", "--crop",
                       "--crop-world", "--downsample", "--origin", "--series"):
            self.assertIn(option, p.stdout)


class ReportSourceTest(TempDirTest):
    """The scanner's metadata (issue 17 item 9) in the report's facts about the scan."""

    def test_a_nikon_scans_voltage_and_current_are_in_the_facts(self):
        from ctvdb.report.facts import scan_facts
        path = phantom(self.tmp, "bracket", dims=(32, 32, 24), seed=3)
        os.rename(os.path.join(self.tmp, "bracket.raw"), os.path.join(self.tmp, "bracket.vol"))
        header = os.path.join(self.tmp, "bracket.xtekVolume")
        with open(header, "w") as f:
            f.write("[XTekCT]\nName=bracket\nVoxelsX=32\nVoxelsY=32\nVoxelsZ=24\nVoxelSizeX=0.05\nVoxelSizeY=0.05\n"
                    "VoxelSizeZ=0.06\nXraykV=160\nXrayuA=62\n")
        scan = ctvdb.open(header, no_cache=True)
        rows = dict(scan_facts(scan, scan.materials()))
        self.assertEqual(rows["scanner: voltage_kv"], "160")
        self.assertEqual(rows["scanner: current_ua"], "62")
        self.assertEqual(rows["scanner: name"], "bracket")
        self.assertEqual(rows["scanner: manufacturer"], "Nikon Metrology")
        plain = ctvdb.open(phantom(self.tmp, "plain", dims=(32, 32, 24), seed=3), no_cache=True)
        self.assertEqual([k for k, _ in scan_facts(plain, plain.materials()) if k.startswith("scanner")], [])

    def test_personal_fields_are_counted_not_shown(self):
        from ctvdb.report.facts import source_facts
        rows = source_facts({"voltage_kv": "150", "hidden_personal_fields": ["patient_name", "patient_id"]})
        self.assertEqual(rows[0], ("scanner: voltage_kv", "150"))
        self.assertEqual(rows[1][0], "scanner: personal fields")
        self.assertIn("2 hidden (patient_name, patient_id;", rows[1][1])
        self.assertNotIn("hidden_personal_fields", [k for k, _ in rows])
