"""Chapter 12: the NAF training on operator recordings (Sec 12.3) and the closed-loop runs behind
the test of Sec 12.3.1 and Tables 12.2-12.3."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import repo_params, with_
from selfconf.chapters.ch12 import specs as T
from selfconf.chapters.ch12.operator import generate_trajectory
from selfconf.io import read_json
from selfconf.rl import runs
from selfconf.rl.training import EPISODES, WEIGHTS
from selfconf.robots import ur5

P = repo_params()

CFG = with_(P.ch12, episodes=3, resume_every=1, env=with_(P.ch12.env, n_steps=30),
              naf=with_(P.ch12.naf, net_arch=(16, 16), batch_size=8, buffer_size=500, learning_starts=5),
              operator=with_(P.ch12.operator, idle_s=0.5), eval=with_(P.ch12.eval, first_steps=10, batch=2))


@pytest.fixture(scope="module")
def recordings():
    return [generate_trajectory(CFG.operator, CFG.scene, 200, np.random.default_rng(k)) for k in range(2)]


def test_training_writes_the_artifacts_and_resumes_exactly(tmp_path, recordings):
    full = T.run_paths(tmp_path / "a", 0)
    rows = runs.train(T.run_spec(CFG, recordings, 0, full), progress=False)
    assert [r["episode"] for r in rows] == [1, 2, 3]
    saved = read_json(full.train / EPISODES)["episodes"]
    assert [r["reward"] for r in saved] == pytest.approx([r["reward"] for r in rows])
    part = T.run_paths(tmp_path / "b", 0)
    assert len(runs.train(T.run_spec(CFG, recordings, 0, part), progress=False, stop_after=2)) == 2
    runs.train(T.run_spec(CFG, recordings, 0, part), progress=False)
    assert (part.train / WEIGHTS).read_bytes() == (full.train / WEIGHTS).read_bytes()
    # the data set is part of the resume key: other recordings never continue this state
    assert T.run_spec(CFG, recordings, 0, full).key != T.run_spec(CFG, recordings[:1], 0, full).key
    # the loaded agent acts as the trained one, on an environment that needs no recordings
    model = T.load_policy(CFG, full.train / WEIGHTS)
    obs = T.make_training_env(CFG, recordings, seed=1).reset(seed=1)[0]
    assert np.array_equal(runs.greedy(model)(obs), runs.greedy(T.run_spec(CFG, recordings, 0, full).load())(obs))


def test_seeds_train_as_one_population_copied_out_per_stage(tmp_path, recordings):
    """ch12.seeds train once as one population; each seed's stage copies its run out, the same
    bytes whichever stage runs first; a seed outside ch12.seeds is an error naming the key."""
    from selfconf.chapters.ch12.population import train_ch12_member
    from selfconf.rl.population import COMPLETE

    def params(data_dir):
        return P.model_copy(update={"data_dir": data_dir, "ch12": with_(CFG, seeds=[0, 1])})

    a1 = train_ch12_member(params(tmp_path / "a"), recordings, 1, progress=False)
    marker = tmp_path / "a" / "ch12" / ".population" / "drl" / COMPLETE
    stamp = marker.stat().st_mtime_ns
    a0 = train_ch12_member(params(tmp_path / "a"), recordings, 0, progress=False)
    assert marker.stat().st_mtime_ns == stamp  # copied, not trained again
    b0 = train_ch12_member(params(tmp_path / "b"), recordings, 0, progress=False)
    assert a0 == T.run_paths(tmp_path / "a", 0)
    for rel in (WEIGHTS, EPISODES):
        assert (a0.train / rel).read_bytes() == (b0.train / rel).read_bytes(), rel
    assert (a0.train / WEIGHTS).read_bytes() != (a1.train / WEIGHTS).read_bytes()  # two members, two agents
    assert [r["episode"] for r in read_json(a1.train / EPISODES)["episodes"]] == [1, 2, 3]
    with pytest.raises(KeyError, match="seed 3 is not one of ch12.seeds"):
        train_ch12_member(params(tmp_path / "a"), recordings, 3, progress=False)


def test_training_episode_plays_the_idle_then_a_recorded_segment(recordings):
    env = T.make_training_env(CFG, recordings, seed=3)
    env.reset(seed=5)
    ref = env.task.reference
    idle = T.idle_steps(CFG)
    assert idle == 10 and ref.shape == (30, 3)
    assert np.all(ref[:idle] == ref[idle])  # 0.5 s idle at the segment's first point
    seg = ref[idle:]
    assert any(any(np.array_equal(seg, r[s:s + len(seg)]) for s in range(len(r) - len(seg) + 1)) for r in recordings)


def test_runs_sum_the_per_step_indices(recordings):
    refs = [r[:20] for r in recordings]
    home = ur5.forward_kinematics(ur5.home_qpos())
    res, seconds = T.run_references(lambda obs: np.zeros((len(obs), 6)), refs, CFG, trace=True)
    assert res["R_n"].shape == (2,) and seconds >= 0
    # the robot stays at home: R_n = -c1 sum Huber(|home - p*_k|), R̂_n = -c1 sum d^2/2
    d = np.linalg.norm(np.stack(refs) - home, axis=2)
    huber = np.where(d < 0.1, 0.5 * d * d, 0.1 * (d - 0.05))
    np.testing.assert_allclose(res["R_n"], -1000 * huber.sum(1), rtol=1e-6)
    np.testing.assert_allclose(res["R_n_first"], -1000 * huber[:, :10].sum(1), rtol=1e-6)
    np.testing.assert_allclose(res["Rhat_n"], -1000 * 0.5 * (d * d).sum(1), rtol=1e-6)
    np.testing.assert_allclose(res["p_target"], np.stack(refs))  # what the controller was sent, float64
    assert res["action"].shape == (2, 20, 6) and res["d_obstacle"].shape == (2, 20)
    with pytest.raises(ValueError, match="same shape|must all have shape"):
        T.run_references(lambda obs: np.zeros((len(obs), 6)), [refs[0], refs[1][:10]], CFG)


def test_test_policy_batches_and_keeps_reference_order(recordings):
    refs = [r[:15] for r in recordings] + [recordings[0][5:20]]
    act = lambda obs: np.zeros((len(obs), 6))  # noqa: E731
    whole = T.test_policy(act, refs, CFG, progress=False)
    assert whole["n"] == 3 and len(whole["runs"]["R_n"]) == 3
    one, _ = T.run_references(act, refs[2:], CFG)
    assert whole["runs"]["R_n"][2] == pytest.approx(float(one["R_n"][0]))


def test_mpc_closed_loop_on_the_simulated_ur5_never_collides():
    """The MPC of Sec 12.4 in the MuJoCo scene (not its own single-integrator model) on a reference
    through the box: the robot goes around it, and the runs report the indices as for DRL."""
    from selfconf.chapters.ch12.experiments import make_mpc, mpc_runs
    from selfconf.chapters.ch12.operator import crosses_obstacle
    from selfconf.config import Params, load_params

    base = load_params()
    p = Params.model_validate({**base.model_dump(), "ch12": CFG.model_dump()})
    ref = generate_trajectory(CFG.operator, CFG.scene, 120, np.random.default_rng(7))
    assert crosses_obstacle(ref, CFG.scene)
    res, seconds, failures = mpc_runs(make_mpc(p), [ref], p)
    assert res["collisions"][0] == 0 and res["min_d_obstacle"][0] > 0
    assert res["action"].shape == (1, 120, 6) and np.all(np.abs(res["action"]) <= ur5.velocity_limits())
    assert failures == 0 and seconds > 0
