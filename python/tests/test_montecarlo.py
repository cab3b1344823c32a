"""Tests of balsim.montecarlo() (python/balsim_module.cpp): the module and `balsim montecarlo`
share the runner and the statistics (src/studies/montecarlo.cpp, report.cpp), so the samples
must agree with the CLI's samples.csv byte for byte and the statistics with its stats.json.
Environment: as test_balsim.py (PYTHONPATH, BALSIM_BINARY, BALSIM_SOURCE_DIR)."""
import json
import os
import subprocess

import numpy as np
import pytest

import balsim

SRC = os.environ["BALSIM_SOURCE_DIR"]
CLI = os.environ["BALSIM_BINARY"]
ROBOT9_MC = os.path.join(SRC, "vehicles", "robot9_dispersion.yaml")
N = 12  # samples: enough for every statistic to exist, a fraction of a second of flying


def cli_study(tmp_path, *args):
    out = tmp_path / "mc"
    p = subprocess.run([CLI, "montecarlo", ROBOT9_MC, "--samples", str(N), "--seed", "7", "--no-plots", "-q",
                        "--output-dir", str(out), *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    with open(out / "samples.csv") as f:
        csv_text = f.read()
    with open(out / "stats.json") as f:
        stats = json.load(f)
    return csv_text, stats


def test_same_samples_and_stats_as_the_cli(tmp_path):
    csv_text, stats = cli_study(tmp_path, "-j", "2")
    r = balsim.montecarlo(balsim.load(ROBOT9_MC), samples=N, seed=7, threads=2)
    assert r["samples_csv"] == csv_text
    assert r["stats"] == stats
    # The arrays are the CSV's columns; its numbers are shortest round-trip text, so float() is exact.
    lines = csv_text.splitlines()
    header = lines[0].split(",")
    body = [l.split(",") for l in lines[1:]]
    assert len(r["status"]) == N and r["status"] == [b[header.index("status")] for b in body]
    for name, a in r["samples"].items():
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (N,)
        assert np.array_equal(a, np.array([float(b[header.index(name)]) for b in body])), name


def test_results_do_not_depend_on_threads_and_follow_the_seed():
    v = balsim.load(ROBOT9_MC)
    one = balsim.montecarlo(v, samples=N, seed=7, threads=1)
    two = balsim.montecarlo(v, samples=N, seed=7, threads=2)
    other = balsim.montecarlo(v, samples=N, seed=8, threads=2)
    assert one["samples_csv"] == two["samples_csv"]
    assert other["samples_csv"] != one["samples_csv"]


def test_a_dispersion_set_by_key_path_is_used():
    v = balsim.load(ROBOT9_MC)
    v["dispersions.parameters[0].normal.sigma"] = 0.0  # thrust factor no longer dispersed
    r = balsim.montecarlo(v, samples=N, seed=7, threads=2)
    base = balsim.montecarlo(balsim.load(ROBOT9_MC), samples=N, seed=7, threads=2)
    col = next(k for k in r["samples"] if k.startswith("motors[0].thrust_factor"))
    assert np.all(r["samples"][col] == r["samples"][col][0])  # every draw the nominal
    assert np.ptp(base["samples"][col]) > 0.0


def test_input_errors_are_located():
    with pytest.raises(balsim.InputError) as e:
        balsim.montecarlo(balsim.load(os.path.join(SRC, "vehicles", "robot9.yaml")), samples=N)
    assert e.value.key.startswith("dispersions")
    with pytest.raises(balsim.InputError) as e:
        balsim.montecarlo(balsim.load(ROBOT9_MC), samples=0)
    assert e.value.key == "samples"
