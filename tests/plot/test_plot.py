#!/usr/bin/python3
"""Checks python/mixme_plot.py and mixme.read on synthetic run folders (make_fixture.py)
and, when MIXME_PLOT_RUNS names real run folders, on those. Run with Debian's python:

    /usr/bin/python3 -m unittest discover -s tests/plot -p 'test_*.py'

The figures are inspected through matplotlib (the Figure objects and the JSON sidecar that
describe_figure writes), not just checked for a non-empty file.
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "python"))
sys.path.insert(0, HERE)

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import numpy as np  # noqa: E402

import make_fixture  # noqa: E402
import mixme_plot as mp  # noqa: E402
from mixme import read as mr  # noqa: E402

SCRIPT = os.path.join(SOURCE, "python", "mixme_plot.py")


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


class FixtureTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        os.environ["MPLCONFIGDIR"] = os.path.join(cls.tmp.name, "mplconfig")
        cls.runs = os.path.join(cls.tmp.name, "runs")
        make_fixture.main(cls.runs)
        cls.out = os.path.join(cls.tmp.name, "figures")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def run_dir(self, name):
        return os.path.join(self.runs, name)

    def sidecar(self, kind, *runs, formats=("png",)):
        result = run_script("--kind", kind, "--runs", *runs, "--out", self.out,
                            "--formats", ",".join(formats))
        self.assertEqual(result.returncode, 0, result.stderr)
        stem = kind.replace("-", "_")
        for ext in (*formats, "json"):
            path = os.path.join(self.out, f"{stem}.{ext}")
            self.assertGreater(os.path.getsize(path), 1000 if ext != "json" else 10, path)
        with open(os.path.join(self.out, f"{stem}.json")) as f:
            return json.load(f)

    # --- mixme_read ---------------------------------------------------------------------

    def test_read_run_and_checkpoint(self):
        run = mr.read_run(self.run_dir("ant-mixme-h64-s1"))
        self.assertEqual((run.task, run.method, run.seed, run.hidden), ("ant", "mixme", 1, 64))
        self.assertEqual(list(run.metrics.columns), mr.METRICS_COLUMNS)
        self.assertEqual(len(run.metrics), make_fixture.ITERATIONS + 1)
        ckpt = run.checkpoint()
        self.assertEqual(ckpt.descriptor_dim, 4)
        self.assertEqual(ckpt.num_agents, 4)
        best = ckpt.best_cell()
        self.assertEqual(ckpt.fitness[best], np.nanmax(ckpt.fitness))
        self.assertEqual([len(a) for a in ckpt.team(best)], [10, 13, 16, 19])
        self.assertEqual(ckpt.config["method"], "mixme")
        self.assertEqual(mr.read_status(run.path), "finished")

    def test_find_runs_expands_folders(self):
        self.assertEqual(len(mr.find_runs([self.runs])), 24)
        self.assertEqual(mr.find_runs([self.run_dir("ant-naive-h64-s2")]),
                         [self.run_dir("ant-naive-h64-s2")])

    def test_find_config_value_nested_and_dotted(self):
        config = {"task": {"robot": "ant"}, "policy": {"hidden": [32, 32]}, "seed": 3}
        self.assertEqual(mr.find_config_value(config, ["robot"]), "ant")
        self.assertEqual(mr.find_config_value(config, ["policy.hidden"]), [32, 32])
        self.assertEqual(mr.hidden_size(config), 32)
        self.assertIsNone(mr.find_config_value(config, ["missing"]))

    def test_errors_name_the_path(self):
        missing = os.path.join(self.tmp.name, "nope")
        with self.assertRaisesRegex(mr.RunError, "run folder not found: .*nope"):
            mr.find_runs([missing])
        empty = os.path.join(self.tmp.name, "empty")
        os.makedirs(empty, exist_ok=True)
        with self.assertRaisesRegex(mr.RunError, "no run folders"):
            mr.find_runs([empty])
        with self.assertRaisesRegex(mr.RunError, "checkpoint.h5 not found"):
            mr.read_checkpoint(empty)
        result = run_script("--kind", "curves", "--runs", missing, "--out", self.out)
        self.assertEqual(result.returncode, 2)
        self.assertIn("run folder not found", result.stderr)

    def test_bad_metrics_columns(self):
        folder = os.path.join(self.tmp.name, "badmetrics")
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, "metrics.csv"), "w") as f:
            f.write("iteration,qd_score\n0,1\n")
        with self.assertRaisesRegex(mr.RunError, "lacks columns evaluations"):
            mr.read_metrics(folder)

    # --- figures ------------------------------------------------------------------------

    def test_curves_panels_and_series(self):
        doc = self.sidecar("curves", self.runs, formats=("png", "svg"))
        self.assertEqual(doc["kind"], "curves")
        axes = doc["axes"]
        self.assertEqual(len(axes), 3 * 3)  # 3 tasks x 3 metrics
        titles = [a["title"] for a in axes]
        self.assertIn("ant: QD score", titles)
        self.assertIn("hopper: Coverage", titles)
        self.assertIn("walker2d: Max fitness", titles)
        for a in axes:
            self.assertEqual(a["xlabel"], "Environment steps")
            labels = sorted(s["label"] for s in a["lines"])
            self.assertEqual(len(labels), 3, a)
            self.assertTrue(labels[0].startswith("Mix-ME"), labels)
            self.assertEqual(a["bands"], 3)  # std band per method (2+ seeds)
        hopper = next(a for a in axes if a["title"] == "hopper: QD score")
        self.assertIn("SA-ME (n=4)", [s["label"] for s in hopper["lines"]])

    def test_curve_statistics_across_seeds(self):
        runs = [mr.read_run(self.run_dir(f"ant-mixme-h64-s{s}")) for s in (1, 2)]
        grid, mean, std = mp.seed_statistics(runs, "iteration", "qd_score")
        a, b = (r.metrics["qd_score"].to_numpy() for r in runs)
        np.testing.assert_allclose(mean, (a + b) / 2)
        np.testing.assert_allclose(std, np.abs(a - b) / 2)
        # env steps differ between seeds: interpolated onto the common range
        grid, mean, _ = mp.seed_statistics(runs, "env_steps", "qd_score")
        self.assertEqual(len(grid), mp.CURVE_POINTS)
        self.assertGreaterEqual(grid[0], max(r.metrics["env_steps"].iloc[0] for r in runs))
        self.assertLessEqual(grid[-1], min(r.metrics["env_steps"].iloc[-1] for r in runs))

    def test_curves_fall_back_to_evaluations(self):
        run = mr.read_run(self.run_dir("ant-mixme-h64-s1"))
        run.metrics["env_steps"] = 0
        fig = mp.plot_curves([run])
        self.assertEqual(fig.axes[0].get_xlabel(), "Evaluations")
        line = fig.axes[0].get_lines()[0]
        np.testing.assert_array_equal(line.get_xdata(), run.metrics["evaluations"])

    def test_archive_layouts(self):
        doc = self.sidecar("archive", self.run_dir("hopper-mixme-h64-s1"),
                           self.run_dir("walker2d-mixme-h64-s1"),
                           self.run_dir("ant-mixme-h64-s1"))
        hopper, walker, ant = doc["axes"]
        self.assertIn("hopper", hopper["title"])
        self.assertEqual(hopper["images"][0]["shape"][0], 1)  # 1-D strip
        self.assertEqual(walker["images"][0]["shape"], [8, 8])  # grid heatmap
        self.assertEqual(ant["images"][0]["shape"], [25, 25])  # nested 5x5 of 5x5
        # every filled grid cell is one filled pixel of the heatmap
        ckpt = mr.read_checkpoint(self.run_dir("walker2d-mixme-h64-s1"))
        self.assertEqual(walker["images"][0]["filled"], int(ckpt.filled.sum()))

    def test_nested_projection_places_cells(self):
        run = mr.read_run(self.run_dir("ant-single-h64-s1"))
        ckpt = run.checkpoint()
        image, _, layout = mp.archive_image(ckpt, run.config, nested_bins=4)
        self.assertEqual(layout, "nested")
        cell = ckpt.best_cell()
        d0, d1, d2, d3 = np.clip((ckpt.descriptors[cell] * 4).astype(int), 0, 3)
        self.assertEqual(image[d1 * 4 + d3, d0 * 4 + d2], ckpt.fitness[cell])
        self.assertAlmostEqual(np.nanmax(image), np.nanmax(ckpt.fitness))

    def test_cvt_2d_voronoi_raster(self):
        run = mr.read_run(self.run_dir("ant-single-h64-s1"))
        ckpt = run.checkpoint()
        ckpt.centroids = ckpt.centroids[:, :2]
        ckpt.descriptors = ckpt.descriptors[:, :2]
        image, extent, layout = mp.archive_image(ckpt, run.config, resolution=50)
        self.assertEqual((layout, image.shape, extent), ("voronoi", (50, 50), [0, 1, 0, 1]))
        # the pixel nearest a filled centroid shows that centroid's fitness
        cell = ckpt.best_cell()
        px, py = (np.round(ckpt.centroids[cell] * 49)).astype(int)
        self.assertEqual(image[py, px], ckpt.fitness[cell])

    def test_relative_bars_ordered_by_agents(self):
        doc = self.sidecar("relative", self.runs)
        (ax,) = doc["axes"]
        self.assertEqual(ax["xticklabels"], ["walker2d\n(2 agents)", "hopper\n(3 agents)",
                                             "ant\n(4 agents)"])
        bars = {b["label"]: b["heights"] for b in ax["bars"]}
        self.assertEqual(sorted(bars), ["Mix-ME", "Naive MA-ME"])
        # fixture: mixme = 1.5 x single, naive = 1.2 x single in QD score scale
        for heights in zip(bars["Naive MA-ME"], bars["Mix-ME"]):
            self.assertGreater(heights[0], 0)
            self.assertGreater(heights[1], heights[0])

    def test_relative_value(self):
        runs = mr.read_runs([self.run_dir(f"ant-{m}-h64-s1") for m in ("single", "mixme")])
        fig = mp.plot_relative(runs)
        (bars,) = [c for c in fig.axes[0].containers if hasattr(c, "patches")]
        (bar,) = bars.patches
        single, mixme = (r.final("qd_score") for r in runs)
        self.assertAlmostEqual(bar.get_height(), 100 * (mixme / single - 1))

    def test_relative_needs_baseline(self):
        runs = mr.read_runs([self.run_dir("ant-mixme-h64-s1")])
        with self.assertRaisesRegex(mp.PlotError, "baseline method 'single'"):
            mp.plot_relative(runs)

    def test_generalisation_lines(self):
        doc = self.sidecar("generalisation", self.runs)
        self.assertEqual(len(doc["axes"]), 6)  # 3 tasks x (gravity, leg)
        for ax in doc["axes"]:
            self.assertEqual(ax["ylabel"], "max of median fitness")
            self.assertEqual(len(ax["lines"]), 3)
            for line in ax["lines"]:
                self.assertEqual(line["points"], len(make_fixture.GENERALISATION_MULTIPLIERS))
        xlabels = {ax["title"]: ax["xlabel"] for ax in doc["axes"]}
        self.assertEqual(xlabels["ant: leg"], "leg strength multiplier")
        self.assertEqual(xlabels["ant: gravity"], "gravity multiplier")

    def test_generalisation_reads_method_from_run_config(self):
        table = mp.read_generalisation([self.run_dir("hopper-naive-h16-s2")])
        self.assertEqual(set(table["method"]), {"naive"})
        self.assertEqual(set(table["task"]), {"hopper"})
        self.assertEqual(len(table), 2 * len(make_fixture.GENERALISATION_MULTIPLIERS))

    def test_policy_size(self):
        doc = self.sidecar("policy-size", *[self.run_dir(f"hopper-{m}-h{h}-s{s}")
                                            for m in make_fixture.METHODS for h in (16, 64)
                                            for s in make_fixture.SEEDS])
        (ax,) = doc["axes"]
        self.assertEqual(ax["xlabel"], "hidden units per layer")
        self.assertEqual(ax["xticklabels"], ["16", "64"])
        self.assertEqual(sorted(ax["errorbars"]), ["Mix-ME", "Naive MA-ME", "SA-ME"])

    def test_confidence_interval(self):
        self.assertEqual(mp.confidence_halfwidth(np.array([3.0])), 0.0)
        # t(0.975, 1) = 12.706; std (ddof 1) of [0, 2] = sqrt 2; / sqrt 2 -> 12.706
        self.assertAlmostEqual(mp.confidence_halfwidth(np.array([0.0, 2.0])), 12.7062, 3)


@unittest.skipUnless(os.environ.get("MIXME_BIN") and os.path.isfile(os.environ["MIXME_BIN"]),
                     "MIXME_BIN (the mixme binary) not set")
class CliTest(unittest.TestCase):
    """`mixme plot` / `mixme render` end to end on small real runs of `mixme train`."""

    @classmethod
    def setUpClass(cls):
        cls.bin = os.environ["MIXME_BIN"]
        cls.tmp = tempfile.TemporaryDirectory()
        # Caches of this test only (CVT centroids, matplotlib), not the user's ~/.cache.
        os.environ["MIXME_CACHE_DIR"] = os.path.join(cls.tmp.name, "cvt_cache")
        os.environ["MPLCONFIGDIR"] = os.path.join(cls.tmp.name, "mplconfig")
        cls.runs = os.path.join(cls.tmp.name, "runs")
        small = ["--set", "iterations=4", "--set", "batch_size=16", "--quiet"]
        robot = small + ["--set", "episode_length=40", "--set", "archive.cells=16",
                         "--set", "archive.cvt_samples=1000", "--set", "policy.hidden=8,8"]
        cls.train("arm-mixme", "--task", "arm", "--method", "mixme", *small)
        for method in ("single", "mixme"):
            for seed in (1, 2):
                cls.train(f"hopper-{method}-s{seed}", "--env", "hopper", "--method", method,
                          "--seed", str(seed), *robot)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    @classmethod
    def train(cls, name, *args):
        result = subprocess.run([cls.bin, "train", *args, "--out",
                                 os.path.join(cls.runs, name)], capture_output=True, text=True)
        if result.returncode != 0:
            raise AssertionError(f"mixme train {' '.join(args)} failed: {result.stderr}")

    def plot(self, kind, *runs):
        out = os.path.join(self.tmp.name, "figures")
        result = subprocess.run([self.bin, "plot", "--kind", kind, "--out", out, "--runs",
                                 *runs], capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(out, f"{kind.replace('-', '_')}.json")) as f:
            return json.load(f)

    def run_dir(self, name):
        return os.path.join(self.runs, name)

    def test_curves_from_real_runs(self):
        doc = self.plot("curves", self.runs)
        titles = [a["title"] for a in doc["axes"]]
        self.assertEqual(titles, ["arm: QD score", "arm: Coverage", "arm: Max fitness",
                                  "hopper: QD score", "hopper: Coverage", "hopper: Max fitness"])
        arm, hopper = doc["axes"][0], doc["axes"][3]
        self.assertEqual(arm["xlabel"], "Evaluations")  # benchmarks simulate no env steps
        self.assertEqual(arm["lines"], [{"label": "Mix-ME (n=1)", "points": 5}])
        self.assertEqual(hopper["xlabel"], "Environment steps")
        self.assertEqual(sorted(s["label"] for s in hopper["lines"]),
                         ["Mix-ME (n=2)", "SA-ME (n=2)"])

    def test_archive_from_real_runs(self):
        doc = self.plot("archive", self.run_dir("arm-mixme"), self.run_dir("hopper-mixme-s1"))
        arm, hopper = doc["axes"]
        arm_ckpt = mr.read_checkpoint(self.run_dir("arm-mixme"))
        self.assertIn("arm", arm["title"])
        self.assertEqual(arm_ckpt.archive_type, "grid")
        self.assertEqual(arm["images"][0]["filled"], int(arm_ckpt.filled.sum()))
        self.assertEqual(hopper["images"][0]["shape"][0], 1)  # 1-D strip
        self.assertGreater(hopper["images"][0]["filled"], 0)

    def test_relative_from_real_runs(self):
        doc = self.plot("relative", *[self.run_dir(f"hopper-{m}-s{s}")
                                      for m in ("single", "mixme") for s in (1, 2)])
        (ax,) = doc["axes"]
        self.assertEqual(ax["xticklabels"], ["hopper\n(3 agents)"])
        runs = mr.read_runs([self.runs])
        final = {m: np.mean([r.final("qd_score") for r in runs
                             if r.task == "hopper" and r.method == m]) for m in ("single", "mixme")}
        self.assertAlmostEqual(ax["bars"][0]["heights"][0],
                               100 * (final["mixme"] / final["single"] - 1), places=6)

    def test_plot_errors_exit_2(self):
        result = subprocess.run([self.bin, "plot", "--kind", "pie", "--runs", self.runs,
                                 "--out", self.tmp.name], capture_output=True, text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("unknown --kind 'pie'", result.stderr)
        self.assertIn("policy-size", result.stderr)
        result = subprocess.run([self.bin, "plot", "--kind", "relative", "--runs",
                                 self.run_dir("arm-mixme"), "--out", self.tmp.name],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("baseline method 'single'", result.stderr)

    def test_render_frames_of_real_elite(self):
        frames = os.path.join(self.tmp.name, "frames")
        result = subprocess.run([self.bin, "render", "--run", self.run_dir("hopper-mixme-s1"),
                                 "--best", "--frames-dir", frames, "--width", "64",
                                 "--height", "48"],
                                capture_output=True, text=True)
        if "without offscreen rendering" in result.stderr:
            self.skipTest("mixme built without MIXME_WITH_RENDER")
        self.assertEqual(result.returncode, 0, result.stderr)
        steps = int(result.stdout.split(" steps")[0].rsplit(" ", 1)[1])
        pngs = sorted(f for f in os.listdir(frames) if f.endswith(".png"))
        self.assertEqual(len(pngs), steps + 1)
        with open(os.path.join(frames, pngs[0]), "rb") as a, \
                open(os.path.join(frames, pngs[-1]), "rb") as b:
            self.assertNotEqual(a.read(), b.read())
        # The replay is the episode `mixme eval` plays for that cell (same initial-state stream).
        eval_csv = os.path.join(self.tmp.name, "eval.csv")
        cell = int(result.stdout.split(" cell ")[1].split(" ")[0])
        replay_return = float(result.stdout.split("return ")[1].split(" ")[0].rstrip(","))
        evaluated = subprocess.run([self.bin, "eval", "--run", self.run_dir("hopper-mixme-s1"),
                                    "--cell", str(cell), "--episodes", "1", "--csv", eval_csv],
                                   capture_output=True, text=True)
        self.assertEqual(evaluated.returncode, 0, evaluated.stderr)
        import pandas as pd
        row = pd.read_csv(eval_csv).iloc[0]
        self.assertEqual(int(row["cell"]), cell)
        self.assertAlmostEqual(float(row["mean"]), replay_return, places=3)
        result = subprocess.run([self.bin, "render", "--run", self.run_dir("arm-mixme"),
                                 "--frames-dir", frames], capture_output=True, text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("only robot runs can be rendered", result.stderr)


class RealRunsTest(unittest.TestCase):
    """Figures from real run folders made by `mixme train` (MIXME_PLOT_RUNS, ':'-separated)."""

    def test_curves_and_archive_from_real_runs(self):
        runs = [p for p in os.environ.get("MIXME_PLOT_RUNS", "").split(":") if p]
        if not runs:
            self.skipTest("MIXME_PLOT_RUNS not set")
        with tempfile.TemporaryDirectory() as out:
            for kind in ("curves", "archive"):
                result = run_script("--kind", kind, "--runs", *runs, "--out", out)
                self.assertEqual(result.returncode, 0, result.stderr)
            with open(os.path.join(out, "curves.json")) as f:
                curves = json.load(f)
            self.assertEqual(len(curves["axes"]) % 3, 0)
            loaded = mr.read_runs(runs)
            for ax in curves["axes"]:
                self.assertTrue(ax["lines"])
            with open(os.path.join(out, "archive.json")) as f:
                archive = json.load(f)
            self.assertEqual(len(archive["axes"]), len(loaded))
            for ax, run in zip(archive["axes"], loaded):
                self.assertIn(run.task, ax["title"])
                self.assertGreater(ax["images"][0]["filled"], 0)


if __name__ == "__main__":
    unittest.main()
