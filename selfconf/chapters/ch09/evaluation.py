"""Test simulations of a trained policy (Sec 9.4.1: 30 simulations per case; Figure 9.8).

Each test simulation is one episode of the task with the policy's deterministic action mu(x)
(the maximiser of Q, Eq. 3.22) and no exploration noise. Simulation i is seeded ``seed_offset + i``
for every run and checkpoint, so all policies meet the same scenes (common random numbers) and
the scenes never overlap the training seeds.

The simulations run side by side: one batched forward pass of the network per control step for
all of them.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np


def rollouts(predict: Callable[[np.ndarray], np.ndarray], make_env: Callable[[int], object],
             seeds: Sequence[int], trace: bool = False) -> dict[str, np.ndarray]:
    """Run one episode per seed with ``predict`` (batch of observations -> batch of actions).

    Returns per simulation: ``reward`` (total), ``rms_dt`` (RMS of the end-effector to target
    distance d_t over the episode, m), ``collisions`` (steps with d_O <= 0), ``min_d_obstacle`` (m),
    ``sum_R_T`` / ``sum_R_A`` / ``sum_R_O`` (episode sums of the unweighted terms of Eq. 9.6);
    with ``trace`` also ``d_target`` and ``d_obstacle`` per step, shape (n_sims, n_steps), and the
    observations the policy acted on, shape (n_sims, n_steps, obs_dim).
    """
    envs = [make_env(int(s)) for s in seeds]
    obs = np.stack([env.reset(seed=int(s))[0] for env, s in zip(envs, seeds)])
    n = len(envs)
    ret = np.zeros(n)
    terms = np.zeros((n, 3))  # per-simulation sums of the unweighted R_T, R_A, R_O of (9.6)
    d_t, d_o, seen = [], [], [obs.copy()]
    done = np.zeros(n, dtype=bool)
    while not done.all():
        actions = np.asarray(predict(obs))
        rows_t, rows_o = np.full(n, np.nan), np.full(n, np.nan)
        for i, env in enumerate(envs):
            if done[i]:
                continue
            o, r, term, trunc, info = env.step(actions[i])
            obs[i] = o
            ret[i] += r
            terms[i] += (info["R_T"], info["R_A"], info["R_O"])
            rows_t[i], rows_o[i] = info["d_target"], info["d_obstacle"]
            done[i] = term or trunc
        d_t.append(rows_t)
        d_o.append(rows_o)
        if trace:
            seen.append(obs.copy())
    d_t, d_o = np.array(d_t).T, np.array(d_o).T
    out = {
        "reward": ret,
        "rms_dt": np.sqrt(np.nanmean(d_t**2, axis=1)),
        "collisions": np.sum(d_o <= 0.0, axis=1).astype(float),
        "min_d_obstacle": np.nanmin(d_o, axis=1),
        "sum_R_T": terms[:, 0], "sum_R_A": terms[:, 1], "sum_R_O": terms[:, 2],
    }
    if trace:
        out["d_target"], out["d_obstacle"] = d_t, d_o
        out["observations"] = np.stack(seen[:-1], axis=1)  # (n_sims, n_steps, obs_dim)
    for env in envs:
        env.close()
    return out


#: Every this many test steps an observation enters the checks of :func:`naf_properties`.
PROPERTY_STRIDE = 10


def smallest_eigenvalue_of_p(l_mat) -> float:
    """The smallest eigenvalue of P = L L^T (Eq 3.20) over a batch of L (B, n, n), in float64.

    P's eigenvalues are the squared singular values of L, so this is min sigma(L)^2 with the
    singular values taken from L's float32 entries promoted to float64. Forming P first, in
    float32, loses a small eigenvalue: its round-off is ~1e-7 ||L||^2, and with |L_ij| up to
    ``l_offdiag_max`` = 1e2 that is far above eigenvalues near 1e-12, which then read as noise of
    either sign although P is positive definite by construction.
    """
    import torch

    return float(torch.linalg.svdvals(l_mat.double()).min() ** 2)


def naf_properties(net, obs: np.ndarray, n_actions: int = 8, seed: int = 0) -> dict:
    """Eqs (3.18)-(3.22) checked on a trained network over observations ``obs`` (N, obs_dim).

    Returns the smallest eigenvalue of P = L L^T (:func:`smallest_eigenvalue_of_p`), the largest
    advantage A(x, u) over random actions u in the scaled action box (must be <= 0), the largest
    |dQ/du| at u = mu(x) and the largest |Q(x, mu) - V(x)| (both must vanish: mu is the maximiser
    of Q).
    """
    import torch

    x = torch.as_tensor(obs, dtype=torch.float32)
    gen = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        eig = smallest_eigenvalue_of_p(net.l_matrix(x))
        u = torch.rand((n_actions, *x.shape[:1], net.action_dim), generator=gen) * 2 - 1
        a_max = max(float(net.advantage(x, u[k]).max()) for k in range(n_actions))
        gap = (net.q_value(x, net.greedy_action(x)) - net.value(x)).abs().max()
    mu = net.greedy_action(x).detach().requires_grad_(True)
    (grad,) = torch.autograd.grad(net.q_value(x, mu).sum(), mu)
    return {"min_eig_P": eig, "max_A": a_max, "max_grad_at_mu": float(grad.abs().max()),
            "max_q_minus_v_at_mu": float(gap), "observations": int(x.shape[0])}


def scene_seeds(n_sims: int, seed_offset: int) -> list[int]:
    """The scenes of the test simulations (the same for every run and checkpoint)."""
    return [seed_offset + i for i in range(n_sims)]


def evaluate_run(cfg, paths, progress: bool = True, stage: str = "ch9_train") -> dict:
    """Test the final policy of one run (and its checkpoints when it has them); write the results.

    ``cfg`` is the ``Ch9Cfg``, ``paths`` a :class:`selfconf.rl.training.RunPaths`, ``stage`` the DVC
    stage that trained the run (named when its weights are missing). Writes
    ``paths.eval`` (per-simulation indices, and per-checkpoint ones) and ``paths.trace``.
    """
    from tqdm import tqdm

    from selfconf.chapters.ch09.specs import run_spec
    from selfconf.io import save_npz, write_json
    from selfconf.rl.runs import greedy
    from selfconf.rl.training import CHECKPOINTS, load_weights

    seeds = scene_seeds(cfg.eval.n_sims, cfg.eval.seed_offset)
    spec = run_spec(cfg, paths, stage=stage)
    model, make_env = spec.load(), spec.make_env
    final = rollouts(greedy(model), make_env, seeds, trace=True)
    trace = {k: final.pop(k) for k in ("d_target", "d_obstacle")}
    obs = final.pop("observations")
    result = {"case": paths.case, "seed": paths.seed, "test_seeds": seeds, "final": final,
              "naf_properties": naf_properties(model.policy.q_net, obs[:, ::PROPERTY_STRIDE].reshape(-1, obs.shape[-1]))}
    ckpts = sorted((paths.train / CHECKPOINTS).glob("ep*.npz"))
    if ckpts:
        rows = {"episode": [], "rms_dt": [], "collisions": [], "reward": []}
        for path in tqdm(ckpts, desc=f"checkpoints {paths.name}", disable=not progress, leave=False):
            load_weights(model, path)
            res = rollouts(greedy(model), make_env, seeds)
            rows["episode"].append(int(path.stem[2:]))
            for k in ("rms_dt", "collisions", "reward"):
                rows[k].append(res[k])
        result["checkpoints"] = rows
    write_json(paths.eval, result)
    save_npz(paths.trace, **trace)
    return result
