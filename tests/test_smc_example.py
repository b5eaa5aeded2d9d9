"""Relay SMC on the double integrator, Eqs (5.2)-(5.6): finite-time reaching, then x1 ~ exp(-c1 t)."""

import numpy as np
import pytest

from selfconf.chapters.ch05.smc_example import boundary_layer, decay_rate, simulate_relay_smc

DEFAULT = dict(K=1.0, x0=(1.0, 0.0), dt=1e-4, t_end=10.0)  # ch5.smc of params.yaml


@pytest.fixture(scope="module", params=[1.0, 10.0], ids=["c1_1", "c1_10"])
def run(request):
    r = simulate_relay_smc(request.param, **DEFAULT)
    return request.param, r, decay_rate(r)


def test_result_layout(run):
    c1, r, _ = run
    n = int(round(DEFAULT["t_end"] / DEFAULT["dt"])) + 1
    for key in ("t", "x1", "x2", "s", "u"):
        assert r[key].shape == (n,)
    np.testing.assert_allclose(r["s"], c1 * r["x1"] + r["x2"])
    assert set(np.unique(r["u"])) <= {-1.0, 0.0, 1.0}
    np.testing.assert_array_equal(r["u"], -DEFAULT["K"] * np.sign(r["s"]))  # (5.6)


def test_reaches_sliding_in_finite_time_and_stays(run):
    c1, r, d = run
    assert np.isfinite(d["t_reach"]) and 0 < d["t_reach"] < DEFAULT["t_end"]
    after = r["t"] >= d["t_reach"]
    assert np.abs(r["s"][after]).max() <= boundary_layer(DEFAULT["K"], DEFAULT["dt"])
    assert abs(r["s"][0]) > 100 * d["boundary_layer"]
    # sliding mode exists only where the equivalent control is within reach: |c1^2 x1| <= K
    assert c1**2 * abs(d["x1_reach"]) <= DEFAULT["K"] * 1.01


def test_decay_rate_equals_c1(run):
    c1, _, d = run
    assert d["rate"] == pytest.approx(c1, rel=0.05)
    assert d["n_fit"] > 100


def test_c1_1_reaching_time_analytic():
    # from x0 = (1, 0) with u = -1: s = 1 - t^2/2 - t = 0 at t = sqrt(3) - 1 (and |c1^2 x1| < K there)
    r = simulate_relay_smc(1.0, **DEFAULT)
    assert decay_rate(r)["t_reach"] == pytest.approx(np.sqrt(3) - 1, abs=2e-4)


def test_c1_10_crosses_before_sliding():
    d = decay_rate(simulate_relay_smc(10.0, **DEFAULT))
    assert d["t_first_cross"] < 2.0 < d["t_reach"]  # first crossing at ~1.32 s is not sliding


def test_matched_perturbation_rejected_in_sliding():
    r = simulate_relay_smc(1.0, K=1.0, x0=(1.0, 0.0), dt=1e-4, t_end=8.0, eta_amplitude=0.5, eta_frequency_hz=1.0)
    d = decay_rate(r)
    assert np.isfinite(d["t_reach"])
    assert d["rate"] == pytest.approx(1.0, rel=0.01)


def test_no_sliding_gives_nan():
    # too short to reach the surface from s(0) = 10
    d = decay_rate(simulate_relay_smc(10.0, K=1.0, x0=(1.0, 0.0), dt=1e-3, t_end=0.5))
    assert np.isnan(d["t_reach"]) and np.isnan(d["rate"])
