# Every modelling choice the thesis leaves open, and how selfconf resolves it.
# Rendered into the "Deviations" section of thesis_tables.md by the report stage.
# Each entry: id, topic, thesis (what the thesis says or omits), choice (ours), params (params.yaml keys).

- id: D5.1
  topic: Comau inertia matrix (A.2)
  thesis: "B_23 printed as gamma_1 + 2 gamma_6 l_2 cos q_3."
  choice: "B_23 = gamma_1 + gamma_6 l_2 cos q_3: the only value consistent with B_13, B_22 and the planar 3-link structure; B is then symmetric positive definite (tested)."
  params: [ch5.comau.robot.gamma, ch5.comau.robot.l]
- id: D5.2
  topic: Comau Coriolis matrix (A.3)
  thesis: "C_12 misses an operator, C_21 a gamma factor, C_23/C_32 are mislabelled."
  choice: "C(q, qd) derived from B(q) by Christoffel symbols of the first kind; dB/dt - 2C is skew-symmetric and C qd equals the Lagrangian Coriolis vector (tested)."
  params: []
- id: D5.3
  topic: Comau gravity (A.5), gamma_4 term
  thesis: "g_1 = gamma_4 sin q_1 + gamma_5 g sin(q_1+q_2) + gamma_6 g sin(q_1+q_2+q_3): the gamma_4 term has no g."
  choice: "Kept as printed (gravity_on_gamma4 = false): multiplying it by g raises joint 1's torque RMS of Example 1 from ~230 to ~590 N m against the thesis' 208 and makes Example 1 switch at t = 2 s (see the sensitivity table)."
  params: [ch5.comau.robot.gravity_on_gamma4]
- id: D5.4
  topic: Comau joint-angle zero and gravity sign
  thesis: "Fig A.2 (not reproducible from the text) fixes the angle convention; (A.5) as printed is the gravity torque of an arm that hangs at q = 0."
  choice: "q = 0 upright (home pose), so g = -(A.5). With the printed sign, Example 1 leaves the decentralized structure at ~3 s instead of at the inversion (sensitivity table)."
  params: [ch5.comau.robot.zero_pose]
- id: D5.5
  topic: Comau rotor inertias and reduction ratios
  thesis: "J_m and K_r of (5.13)-(5.17) are not given for the Comau."
  choice: "J_m = [1e-3, 1e-3, 1e-4] kg m^2, k_r = [100, 100, 50]: reflected inertias k_r^2 J_m = [10, 10, 0.25] kg m^2 added to the identified link inertia (5.15). Sensitivity to J_m x0.5 / x2 is reported."
  params: [ch5.comau.robot.J_m, ch5.comau.robot.k_r, ch5.comau.sensitivity.J_m_scale]
- id: D5.6
  topic: Decentralized nominal inertia M(q) of (5.16)-(5.17)
  thesis: "M(q) = J_m + K_r^-1 B(q) K_r^-1, a full matrix, although the scheme is described as n decoupled SISO systems."
  choice: "Each joint uses the constant diagonal m_j = k_rj^2 J_mj + B_jj(q*(0)) (the link inertia frozen at the initial reference), so the decentralized law is truly joint-by-joint; everything else is the matched disturbance d."
  params: []
- id: D5.7
  topic: Units of the decentralized ISM on the Comau
  thesis: "(5.17)-(5.19) put the PD and u_11 in acceleration units, but Sec 5.5.2 compares J_1 with P_tau = 150 (a torque) and Table 5.3's K_1 = 1000 only exceeds the perturbation in N m."
  choice: "dec_domain = torque for the Comau: tau = m qdd* + K_D1 e_dot + K_P1 e + v with gains and the ISM action in N m. With it joint 1's e_RMS of Table 5.4 matches to ~2.5% (the PD's slow pole is K_P/K_D = 5 /s either way). Case study 1 keeps the acceleration units of (5.18) (P = 5)."
  params: [ch5.comau.control.dec_domain, ch5.vga.control.dec_domain]
- id: D5.8
  topic: Centralized model error n_hat != n (5.26)
  thesis: "The replica n_hat differs from n, but how is not said."
  choice: "n_hat reproduces (5.8) with the friction terms under-estimated by 5% (friction_model_error = 0.05); with 10% the centralized K = 2 of Table 5.3 no longer dominates joint 3's perturbation and sliding is lost."
  params: [ch5.comau.control.friction_model_error]
- id: D5.9
  topic: ISM discretisation and the integral term (5.50)
  thesis: "Continuous-time design; filter time constant mu and sliding matrix S not given."
  choice: "Every quantity updated at the simulation step; u_1 = K sgn(Sigma) drives Sigma through (5.50) while the plant receives the filtered v of (5.49). mu = 0.05 s (VGA, step 5e-4 s) and 0.01 s (Comau, step 5e-5 s): a shorter mu lets the relay ripple K dt / mu into the estimate (it then crosses P = 5 spuriously). S = [lambda I, I] with lambda = 1."
  params: [ch5.vga.control.mu, ch5.comau.control.mu, ch5.vga.control.S_lambda, ch5.comau.control.S_lambda]
- id: D5.10
  topic: Switching metric and structure hand-over
  thesis: "J = RMS of eta_1 / eta_2 'of the considered joints'; nothing on how a structure starts after a switch."
  choice: "J(t) = RMS over the joints of the active structure's estimate at time t; the entering structure starts with Sigma = 0 and a filter state that keeps the torque continuous (bumpless transfer). t = 0 counts as a switch for the dwell time."
  params: [ch5.vga.control.switching, ch5.comau.control.switching]
- id: D5.11
  topic: VGA reduction-ratio profile and arm details
  thesis: "k_r sinusoidal between 1 and 100 starting at 50; period, direction, rotor inertia, gravity and friction unstated."
  choice: "Period 10 s, rising at t = 0, run of 20 s; J_m = 0.01 kg m^2 (Siciliano's value for this arm); vertical plane with g = 9.81; no friction. The decentralized law uses the current k_r(t), the centralized model the nominal 100."
  params: [ch5.vga.robot.k_r_period, ch5.vga.robot.J_m, ch5.vga.robot.gravity, ch5.vga.sim.t_end]
- id: D5.12
  topic: TVP cruise velocities of the Comau references
  thesis: "Pick-and-place references are sequences of TVPs; cruise velocities not given."
  choice: "qd_c = 1.5 |dq| / T on each segment (inside the bound (2.27))."
  params: [ch5.comau.cruise_factor]
- id: D5.13
  topic: The ten profiles of Table 5.5
  thesis: "Only each profile's qdd_max is given."
  choice: "Example 1's waypoints, out and back in 15 s; the return segment is timed so that its TVP peak acceleration equals qdd_max; where that would need more than half the run, the amplitude is scaled down instead."
  params: [ch5.comau.profiles.qdd_max]
- id: D5.14
  topic: ADRC of Table 5.6
  thesis: "An ESO-based ADRC ([60]) in both structures; no gains."
  choice: "Linear ESO per joint with bandwidth 300 rad/s (beta = 3w, 3w^2, w^3), b0 = 1/m_j (decentralized) or 1 (after inverse dynamics); the PD of Table 5.3 on the observed states; the same switching rule on the ESO estimates."
  params: [ch5.comau.control.adrc]
- id: D5.15
  topic: Velocity measurement
  thesis: "qd measured or estimated by Levant's differentiator."
  choice: "qd measured exactly (no differentiator)."
  params: []
- id: D5.16
  topic: Fig 5.1 double integrator
  thesis: "x0 and the perturbation of Fig 5.1 are not given."
  choice: "x0 = (1, 0), no perturbation, relay gain K = 1 of (5.4)."
  params: [ch5.smc]
