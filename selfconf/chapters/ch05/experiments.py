"""Chapter 5 experiments built from the case factories: the rows of Tables 5.4-5.6.

Stages in ``pipeline/`` call these and only write what they return.
"""

from __future__ import annotations

import numpy as np

from selfconf.config import ComauCaseCfg, ControllerCfg
from selfconf.control.cases import CaseSetup, comau_example, comau_profile
from selfconf.control.switched import SimResult, simulate

STRUCTURES = ("sw", "dec", "cen")


def run_case(setup: CaseSetup, ctrl: ControllerCfg, mode: str, method: str = "ism",
             log_every: int = 1) -> SimResult:
    """One closed-loop run of ``setup`` under structure ``mode`` ("sw", "dec" or "cen")."""
    return simulate(setup.robot, ctrl, setup.reference, setup.dt, setup.q0, k_r=setup.k_r,
                    k_r_nominal=setup.k_r_nominal, mode=mode, method=method, log_every=log_every)


def sliding_band(setup: CaseSetup, ctrl: ControllerCfg) -> np.ndarray:
    """Width of the discrete-time sliding band per joint: |Sigma| may reach one step of the
    largest Sigma_dot the relay can produce, 2 dt K W / m (dec.) or 2 dt K (cen.)."""
    if ctrl.dec_domain == "torque":
        k_r = setup.k_r if setup.k_r is not None else setup.k_r_nominal[None, :]
        m_min = (k_r ** 2).min(axis=0) * setup.robot.J_m + np.diag(setup.robot.B(setup.reference.q[0]))
        dec = np.asarray(ctrl.dec.K) / m_min
    else:
        dec = np.asarray(ctrl.dec.K, float)
    return 2.0 * setup.dt * np.maximum(dec, np.asarray(ctrl.cen.K, float))


def comau_table(cfg: ComauCaseCfg, example: str, method: str = "ism", log_every: int = 1):
    """Switched, decentralized-only and centralized-only runs of one example (Tables 5.4, 5.6)."""
    setup = comau_example(cfg, example)
    return setup, {m: run_case(setup, cfg.control, m, method, log_every) for m in STRUCTURES}


def pct_improvement(reference: float, switched: float) -> float:
    """Delta% of Table 5.5: (reference - switched) / reference * 100."""
    return 100.0 * (reference - switched) / reference


def profile_rows(cfg: ComauCaseCfg, progress=None) -> list[dict]:
    """Table 5.5: for each q_ddot_max, eta_1 RMS of dec.-only vs switched and eta_2 RMS of
    cen.-only vs switched (RMS over joints and over the steps each structure was active)."""
    rows = []
    for qdd in cfg.profiles.qdd_max:
        setup = comau_profile(cfg, qdd)
        res = {m: run_case(setup, cfg.control, m, log_every=max(1, setup.reference.q.shape[0]))
               for m in STRUCTURES}
        sw = res["sw"].summary
        row = {"qdd_max": qdd,
               "eta1_dec": res["dec"].summary["eta1_rms_all"], "eta1_sw": sw["eta1_rms_all"],
               "eta2_cen": res["cen"].summary["eta2_rms_all"], "eta2_sw": sw["eta2_rms_all"],
               "fraction_centralized": sw["fraction_centralized"], "n_switches": len(sw["switch_times"])}
        row["d_eta1_pct"] = (pct_improvement(row["eta1_dec"], row["eta1_sw"])
                             if row["eta1_sw"] is not None else None)
        row["d_eta2_pct"] = (pct_improvement(row["eta2_cen"], row["eta2_sw"])
                             if row["eta2_sw"] is not None else None)
        rows.append(row)
        if progress is not None:
            progress.update(1)
    return rows


def comau_variant(cfg: ComauCaseCfg, **robot_changes) -> ComauCaseCfg:
    """A copy of the Comau case with some robot parameters replaced (sensitivity studies)."""
    robot = type(cfg.robot).model_validate({**cfg.robot.model_dump(), **robot_changes})
    return cfg.model_copy(update={"robot": robot})


def sensitivity_variants(cfg: ComauCaseCfg) -> dict[str, ComauCaseCfg]:
    """The model variants of the Comau sensitivity table: the baseline, each J_m scale of
    ``cfg.sensitivity``, g on the gamma_4 term (D5.3) and the hanging zero pose (D5.4)."""
    variants = {"baseline": cfg}
    for scale in cfg.sensitivity.J_m_scale:
        variants[f"J_m x{scale:g}"] = comau_variant(cfg, J_m=[scale * j for j in cfg.robot.J_m])
    variants["g on gamma_4"] = comau_variant(cfg, gravity_on_gamma4=not cfg.robot.gravity_on_gamma4)
    other = "hanging" if cfg.robot.zero_pose == "upright" else "upright"
    variants[f"zero pose {other}"] = comau_variant(cfg, zero_pose=other)
    return variants


def sensitivity_rows(cfg: ComauCaseCfg, example: str = "ex1", progress=None) -> list[dict]:
    """Example ``example`` (Table 5.4's quantities, joint 1, and the switch times) per variant."""
    rows = []
    for name, variant in sensitivity_variants(cfg).items():
        _, runs = comau_table(variant, example, log_every=10 ** 9)
        rows.append({"variant": name,
                     **{f"e_rms_{m}": runs[m].summary["e_rms"][0] for m in STRUCTURES},
                     **{f"tau_rms_{m}": runs[m].summary["tau_rms"][0] for m in STRUCTURES},
                     "eta1_rms_dec": runs["dec"].summary["eta1_rms"][0],
                     "eta2_rms_cen": runs["cen"].summary["eta2_rms"][0],
                     "switch_times_sw": runs["sw"].summary["switch_times"]})
        if progress is not None:
            progress.update(1)
    return rows
