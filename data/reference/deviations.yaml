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
- id: D6.1
  topic: Chapter 6 simulation
  thesis: "Simulink (ode1) at T = 5e-5 s, framework elements exchanged every 0.05 s with a MATLAB/TensorFlow NAF."
  choice: "The compiled Chapter 5 loop (same plant, gains and 5e-5 s step, semi-implicit Euler) behind a dm_control Physics; one decision runs its 1000 steps in one compiled call. With a constant structure the stepped run equals the one-call Chapter 5 run bit for bit (tested)."
  params: [ch5.comau.sim.dt, ch6.episode.decision_dt]
- id: D6.2
  topic: Chapter 6 episode and initial structure
  thesis: "500 episodes of 100 steps of 0.05 s; the structure at the initial instant is chosen randomly."
  choice: "The random structure runs the first 0.05 s; the agent chooses the other 99 intervals (5 s in all). The end is a time limit (bootstrapped), not a termination."
  params: [ch6.episodes, ch6.episode.t_final]
- id: D6.3
  topic: Reward (6.17) normalisation
  thesis: "r_torque, r_e, r_e_dot, r_e_ddot are Euclidean norms of the normalised torques and errors; the normalisation is not given."
  choice: "Per-joint RMS over the interval's 1000 simulation steps (a switch's torque peak between two samples counts), divided by: the Smart S2 torque limits of joints 2, 3, 5 (1424, 413, 38.9 N m), the half-range of the sampled motion (pi/2), the joints' maximum speeds (115, 200, 360 deg/s) and 10 rad/s^2; the Euclidean norm over the joints. The cost at which always-centralized and always-decentralized break even (reported in ch6.json) depends on these scales, so the meaning of cost 50 and 200 does too."
  params: [ch6.reward]
- id: D6.4
  topic: Action (6.16) from NAF's continuous output
  thesis: "The action is the flag sigma = 1, 2; NAF is used because it needs no discretisation."
  choice: "NAF outputs a in [1, 2]; sigma = round(a) (decentralized below 1.5). Actions outside [1, 2] raise an error."
  params: []
- id: D6.5
  topic: Observation (6.15)
  thesis: "e, e_dot, e_ddot (numerical), eta (ISM estimates), tau, sampled at each step; units of eta not stated."
  choice: "Values at the decision instant; e_ddot the backward difference of e_dot over the last simulation step; eta as a joint torque (the torque-domain decentralized estimate as it is, the centralized acceleration estimate times B_hat(q)); each divided by the reward's scale (eta and tau by the torque scale), then normalised by NAF's running statistics."
  params: [ch6.reward]
- id: D6.6
  topic: Training trajectories
  thesis: "q0*, q_tm* uniform within the joints' motion ranges, t_m uniform in [0, T_f]; q0 of Fig 6.3 = q0* + [pi/15, 0, 0]."
  choice: "Ranges +-90 deg per joint (the planar model's ranges are not given); t_m in [0.5, 4.5] s (t_m = 0 or T_f makes a segment of zero duration); q(0) = q0* + [12, 0, 0] deg, at rest; cruise factor as Chapter 5."
  params: [ch6.episode.q_range_deg, ch6.episode.t_m_range, ch6.episode.initial_offset_deg]
- id: D6.7
  topic: Switching transient
  thesis: "Each switch causes a peak in the torques (Fig 6.6)."
  choice: "No bumpless transfer in Chapter 6 (the Chapter 5 runs keep theirs): the entering structure restarts its integral sliding mode with Sigma = 0 and a zero estimate, as at t = 0, so the torque jumps (by hundreds of N m when the decentralized structure loses its gravity estimate)."
  params: [ch6.episode.bumpless_transfer, ch5.comau.control]
- id: D6.8
  topic: NAF for the switching block
  thesis: "NAF; no hyperparameters given for Chapter 6."
  choice: "Chapter 9's NAF settings (Table 9.1 values, two hidden layers of 128, batch 128, 1000 warm-up steps) with the reward scaled by 1e-2 in the Q target ((6.17) is O(10-100) per step) and a buffer holding the whole training (50,000)."
  params: [ch6.naf]
- id: D6.9
  topic: Seeds, validation and Fig 6.4's trend
  thesis: "One training per cost; validation on 'a set of predefined trajectories'; a polynomial interpolation of the cumulative rewards."
  choice: "Three seeds per cost, trained as one population per cost (NAF(n_members=3): independent agents in lockstep, equal in distribution to single trainings, not bit-equal to them); validation on the Fig 6.3 trajectory plus 20 random TVPs drawn like the training ones from seeds 10000-10019 (the same for every run), with the fixed structures on the same set; intervals from a stratified bootstrap (seeds, then trajectories); a degree-3 least-squares trend per seed."
  params: [ch6.seeds, ch6.validation, ch6.trend_degree]
- id: D9.1
  topic: Simulator and arm model (Sec 9.3)
  thesis: "V-Rep with the ODE engine at 200 Hz and the vendor's Comau Smart3-S2 model; only the planar identified model (l1, l2, l3, Table A.1) is public."
  choice: "MuJoCo 4.0.1 through dm_control, physics at 200 Hz; a 6-DoF MJCF arm built around l1 = 0.65, l2 = 0.6576 (0.65 forearm + 0.10 elbow offset), l3 = 0.34 m with a 0.15 m shoulder offset; joint ranges, speeds and torque limits from a public Smart S2 controller table (not a Comau datasheet); masses ours; shoulder height 0.695 m (ours) so that the home end-effector is 0.60 m from the line centre. Full table in selfconf/robots/comau_smart3.py."
  params: [ch9.env, ch9.scene]
- id: D9.2
  topic: Low-level velocity loop (Sec 9.2.2)
  thesis: "Near-perfect tracking of the joint-velocity references by the robot's own controller, at maximum torque."
  choice: "A MuJoCo velocity actuator per joint with gain velocity_gain x M_ii(q) (pose-scheduled), torque-limited; 190 1/s, which keeps velocity_gain x dt < 1 so a saturated substep cannot overshoot. Joints reach feasible references within 5% in one 50 ms step (tested)."
  params: [ch9.env.velocity_gain]
- id: D9.3
  topic: Collisions with the obstacle
  thesis: "The sphere is collidable: the physics engine handles the contact."
  choice: "Contacts disabled: the collision geometry (7 capsules) serves distance queries only (mj_geomDistance), the arm passes through the sphere, and a collision is d_O <= 0 (penalised by R_O = 1). The obstacle is a kinematic (mocap) body."
  params: []
- id: D9.4
  topic: Scene placement (Figure 9.3)
  thesis: "Line 2.25 x 0.4 m at 0.875 m height in front of the robot; obstacle path of 2.25 m between robot and target; no coordinates."
  choice: "Line centre at x = 0.95 m; obstacle path along y at x = 0.55 m, at the line's height z = 0.875 m since the ablation (D9.12; before it 1.05 m, passing under the home forearm); deterministic obstacle starts at the -y end."
  params: [ch9.scene.line_x, ch9.scene.path_x, ch9.scene.path_z]
- id: D9.5
  topic: Random obstacle motion (Cases 2, 4)
  thesis: "The sphere can change direction at any time or stop for an interval of time."
  choice: "Per control step: reverse with probability 0.02; stop with probability 0.01 for 5-30 steps."
  params: [ch9.scene.obstacle_motion]
- id: D9.6
  topic: Exploration noise (Table 9.1)
  thesis: "Ornstein-Uhlenbeck, scale 1, decay factor 0.01; the decay law and the OU parameters are not given."
  choice: "scale_e = (1 - 0.01)^e at episode e; OU theta = 0.15, sigma = 0.2 (DDPG paper), dt = 1 control step, in the scaled action space [-1, 1] (mapped to +- the action bound, D9.11)."
  params: [ch9.naf.noise_scale, ch9.naf.noise_decay, ch9.naf.noise_theta, ch9.naf.noise_sigma]
- id: D9.7
  topic: NAF network and batch (Algorithm 2)
  thesis: "No network size, batch size, warm-up, replay capacity or gradient clipping given; 'normalize the mini batch'."
  choice: "Two hidden layers of 128 (ReLU) shared by V, mu and L (256 learned no better in 150-episode trials on Case 1 and ran 30% slower); batch 128; 1000 warm-up steps of uniform random actions; a replay buffer holding a whole training (200,000); gradient-norm clip 10; one gradient step per environment step; observations normalised by running statistics updated from each sampled minibatch (saved with the network)."
  params: [ch9.naf]
- id: D9.8
  topic: Reward scale
  thesis: "Rewards (9.6) of O(1e3-1e4) per step enter the Q target as they are."
  choice: "The Q target uses 1e-4 x r (rewards and reported returns stay in the thesis' units). Unscaled Q-values of O(1e5-1e6) saturate the tanh of mu; in 150-episode trials on Case 1, 1e-3 left RMS(d_t) at 0.6-1.0 m while 1e-4 brought it to 0.3-0.4 m."
  params: [ch9.naf.reward_scale]
- id: D9.9
  topic: Seeds and intervals (Table 9.2)
  thesis: "One training per case; Case 1 is deterministic, Cases 2-4 average 30 test simulations."
  choice: "Five seeds per case, trained as one population per case (NAF(n_members=5): independent agents in lockstep, equal in distribution to single trainings, not bit-equal to them); every case tested on 30 simulations (scenes seeded 10000-10029, common to every run and checkpoint); mean with a stratified bootstrap 95% interval (seeds, then tests)."
  params: [ch9.seeds, ch9.eval]
- id: D9.10
  topic: Figure 9.10 frames
  thesis: "V-Rep screenshots."
  choice: "Offscreen EGL renders of the first test simulation of the Case 4 seed-0 policy at 0, 3, ..., 15 s; where EGL is unavailable the figure says so."
  params: []
- id: D9.11
  topic: The bound on the action qdot* (Sec 9.2.2, Eq 9.5)
  thesis: "The action is the vector of joint-velocity references qdot*; no bound on it is given (a TensorFlow NAF feeds its tanh mu, in [-1, 1], to the simulator as it is)."
  choice: "ch9.env.action_bound: 1.0 rad/s since the ablation (mu's [-1, 1] read as rad/s; the planner mode of Algorithm 3 keeps to it too); 'speed_limits' maps [-1, 1] to each joint's maximum speed (2.0-7.5 rad/s on the Comau), as before the ablation; a bound is never above a joint's speed. ch9_ablation compares the two. The same key bounds the UR5 (ch12.env: 1.0 rad/s too, for the DRL agent and the MPC alike, D12.5) and the VT6 (which takes ch9.env), each capped by its own speeds."
  params: [ch9.env.action_bound, ch12.env.action_bound]
- id: D9.12
  topic: Height of the obstacle's path (Secs 9.2.3, 9.3, 10.2)
  thesis: "The planar section is 'at the same height of the target and the trajectory of the obstacle' (Sec 9.2.3); Sec 10.2 places the sphere on 'the same plane where the target is placed'; the line is at 0.875 m."
  choice: "ch9.scene.path_z (1.05 m, D9.4, puts the target pose 0.20 m inside the sphere's sweep); ch9_ablation tests the path at the line's height, 0.875 m, the reading of Secs 9.2.3 and 10.2."
  params: [ch9.scene.path_z]
- id: D9.13
  topic: A respondable obstacle (Sec 9.3)
  thesis: "The shape is responsible, hence collidable by the manipulator (i.e., the physics engine will handle the collision reaction)."
  choice: "ch9.scene.obstacle_contacts: false keeps D9.3 (the arm passes through the sphere); true turns on MuJoCo contacts between the kinematic sphere and the arm's capsules only (no self-contacts), so the sphere pushes the arm; a collision is still d_O <= 0. ch9_ablation tests it."
  params: [ch9.scene.obstacle_contacts]
- id: D9.14
  topic: The Chapter 9 ablation and the setup it chooses
  thesis: "One setup, no ablation; converged R is the mean after episode 300 and the tests use 'the trained agent'."
  choice: "ch9_ablation trains each variant (ch9 with some keys replaced) on Cases 1 and 4 with seeds 0-2 at 550 episodes and tests the final policy (not an earlier checkpoint) on Chapter 9's 30 test scenes. The variant the ablation supports is computed: the fewest test simulations with a collision over both cases, ties to the lower mean RMS(d_t); ch9_ablation.chosen names the variant ch9 is (checked), and the report says whether the two agree."
  params: [ch9_ablation]
- id: D9.15
  topic: The learning rate over a training (Table 9.1)
  thesis: "Learning rate eta = 0.001 'for stochastic gradient descent'; whether it is constant is not said. The loss 'steers towards zero towards the end of the exploration phase'."
  choice: "ch9.naf.learning_rate_final: eta falls linearly from 1e-3 at the first update to 1e-5 at the last (SB3 schedule of the remaining progress). With a constant 1e-3 the TD loss grows 50-250x once the exploration noise is below a few per cent and the policy collapses late (ch9_ablation: bound_height against bound_height_lrdecay); the decaying rate keeps the loss flat and the late policy avoiding. null restores a constant eta. Chapter 12's UR5 agent takes the same decay (ch12.naf.learning_rate_final), Chapter 13's VT6 agent ch9.naf itself."
  params: [ch9.naf.learning_rate_final, ch12.naf.learning_rate_final]
- id: D9.16
  topic: The range of the random initial configuration (Sec 9.5; the protocol of Sec 11.4)
  thesis: "'The initial joint position q_i0 is initialized by sampling with a uniform distribution over each joint's motion range'; the same section calls it 'a randomly perturbed' configuration. Sec 11.4 tests 'with random initial robot configuration'."
  choice: "ch9.env.random_init_range: 1.0, the whole range of each joint (the first sentence), for the random-init cases of Chapter 9 and the protocol of Chapter 11. A value below 1 draws from that fraction of each joint's range around home (a perturbed home): the second reading, not run at thesis scale yet."
  params: [ch9.env.random_init_range]
- id: D10.1
  topic: Transfer learning setup (Sec 10.1)
  thesis: "Model transfer loads the learned Q parameters (Algorithm 2, line 1); experience transfer initialises the replay buffer with the previous training's quadruplets (line 3); one training per variant."
  choice: "Model: online and target networks and the input normaliser from the source's weights.npz. Experience: the source's whole buffer (198,000 transitions) copied, oldest first, into a buffer of 400,000 so nothing is overwritten. Source run <case>_s<seed> feeds target seed <seed>; ex novo for Table 10.1 is Chapter 9's Case 4 training of the same seed. Three seeds; each mode's three seeds train as one population (NAF(n_members=3), member k from source run <case>_s<k>: independent agents in lockstep, equal in distribution to single trainings, not bit-equal to them); Eqs (10.1)-(10.2) of the seed means, plus the per-seed paired values with a bootstrap interval."
  params: [ch10.table_10_1, ch10.experience_buffer_size, ch10.seeds]
- id: D10.2
  topic: Warm-up after a transfer
  thesis: "Algorithm 2 has no warm-up."
  choice: "Chapter 9's 1000 uniform-random warm-up steps are dropped once anything is transferred (learning_starts = 0): the transferred model acts, and the transferred buffer is sampled, from the first step. SB3's learn() would otherwise restart the warm-up."
  params: [ch10.learning_starts_after_transfer]
- id: D10.3
  topic: Scenarios of Sec 10.2 (Figure 10.1)
  thesis: "Case 5: target moving at 0.15 m/s on a linear path, obstacle moving randomly on its line; Case 6: random fixed target, obstacle moving randomly in a 1.3 m x 0.75 m area overlapping the production line; Case 7: the obstacle moving in 3-D."
  choice: "Case 5: the target starts uniform on the line and moves along it (y) at 0.15 m/s, reflected at its ends, direction random. Cases 6-7: the obstacle's area is 0.75 m (x) x 1.3 m (y), centred at x = 0.8 m over the line at the path height (Case 7: heights 1.05-1.55 m); it starts uniform in the region with a random direction and, per control step, stops or turns to a new uniform direction at the path's rates, reflected at the region's faces; speed 0.2 m/s."
  params: [ch10.cases]
- id: D10.4
  topic: Runs behind Table 10.2
  thesis: "One training per scenario and strategy (Table 10.2 shows one value each)."
  choice: "Two seeds per scenario and strategy (ex novo, model transfer, experience transfer): 18 trainings of 550 episodes, about 10 min each on one core; each case's ex novo seeds train as one population (NAF(n_members=2): independent agents in lockstep, equal in distribution to single trainings, not bit-equal to them), the transfers one training at a time. Table 10.1 uses three seeds; the third seed of Table 10.2 is a params change (ch10.table_10_2_seeds) and 9 more trainings away."
  params: [ch10.table_10_2_seeds]
- id: D12.1
  topic: UR5 model and scene (Figures 12.1-12.2)
  thesis: "A UR5 on a table, a box on the table; V-Rep (ODE at 200 Hz), PyRep."
  choice: "MJCF from the public UR5 CB3 DH table, masses of ur_description, data-sheet limits (+-360 deg, 180 deg/s, 150/28 N m); six capsules as collision geometry; Chapter 9's velocity loop (kv = 190 M_ii(q), gravity compensated, contacts off, a collision is d_O <= 0). The base stands on a 0.25 m riser (table top at z = -0.25 m, so the lowest references, z = -0.23 m, lie just above it); box 0.20 x 0.16 x 0.30 m centred at (0, 0.42) m on the table, in front of the robot; home q = (-90, -90, 90, -90, -90, 0) deg. d_O is the minimum over the box and the table."
  params: [ch12.scene, ch12.env]
- id: D12.2
  topic: Operator data (Sec 12.3)
  thesis: "447,500 points recorded from a 7-DOF human arm tracker: left-right movements of the hand at varying height, 5 s idle before each segment; p* in [-0.57, 0.53] x [-0.15, 0.60] x [-0.23, 0.72] m; every trajectory would collide if followed perfectly."
  choice: "Generated (selfconf/chapters/ch12/operator.py): minimum-jerk left-right sweeps with random duration, height and depth, small dwells, band-limited 8-12 Hz tremor, within the thesis' bounds and the UR5's reach; low sweeps pass through the box, so every test trajectory and every training window crosses an obstacle. Stored as ROS 2 bags (geometry_msgs/PointStamped, 20 Hz); a training episode plays a random segment of the 250 training recordings after a 5 s idle at its first point. Real tracker bags in the same layout replace them."
  params: [ch12.operator]
- id: D12.3
  topic: Timing of the streamed reference
  thesis: "The reference is generated at run time by the operator; the controllers receive p* every 50 ms."
  choice: "Step k places the target at reference[k] and scores the robot against it after the step, while the controller acts on the last sample it received (reference[k-1], in its observation): both controllers are one sample behind the operator."
  params: []
- id: D12.4
  topic: R_n of Eq. (12.2)
  thesis: "R_n = sum (r - R_O), 'without accounting for the obstacle component'."
  choice: "R_n = sum (r + c3 R_O) = -sum (c1 R_T + c2 R_A): the reward with its obstacle term removed (the printed r - R_O would subtract it twice, unweighted)."
  params: [ch12.reward]
- id: D12.5
  topic: The MPC solver (Sec 12.5.1)
  thesis: "ACADO code generation, multiple shooting, Gauss-Newton Hessian, SQP with condensed QPs solved by qpOASES; ROS on a laptop."
  choice: "CasADi 3.8 (selfconf/mpc/teleop_mpc.py), no code generation: the same multiple-shooting FHOCP (12.5), Gauss-Newton SQP (3 iterations per step at most, warm-started from the shifted plan), the condensed QP in du solved by CasADi's qpOASES (OSQP on the sparse QP as an option). Seven spheres fixed to the links cover the six collision capsules; the box is enclosed by the smallest axis-aligned ellipsoid (semi-axes sqrt(3) x half-extents); a sphere of radius r clears it when outside an ellipsoid that contains the ellipsoid's Minkowski sum with the ball (b_j^2 = a_j^2 + r^2 + r(s + a_j^2/s), s minimising the volume; a_j + r would not be conservative); the table is a plane under every sphere. p* is extrapolated with a 3-step backward-difference speed. (12.5) bounds neither q nor u; ours keeps q in the joint ranges and |u| within ch12.env.action_bound, the DRL agent's own bound (Sec 12.5.2 finds the two controllers' inputs of consistent amplitude), capped by the UR5's speeds. A failed QP never stops a run: the step keeps the last good iterate or the shifted plan, and the failures are counted."
  params: [ch12.mpc, ch12.env.action_bound]
- id: D12.6
  topic: Real-time experiments (Sec 12.5)
  thesis: "25 experiments on the real UR5; Set 1 with DRL live, Set 2 with MPC live on a faster reference; the other controller given the recorded reference."
  choice: "Closed-loop simulation against the generated operator signal, streamed one sample per step; the live run's received reference is written as a bag and the other controller runs on what is read back. A simulated operator does not react to the robot, so live and recorded references coincide: Table 12.2 is Set 1 (25 runs); Set 2 has 25 runs of references sped up 2x."
  params: [ch12.operator.n_experiments, ch12.operator.n_fast, ch12.operator.fast_factor]
- id: D12.7
  topic: Trainings behind Chapter 12
  thesis: "One training of 700 episodes; its agent is tested and used in the experiments."
  choice: "Two trainings (seeds 0 and 1), trained as one population (NAF(n_members=2): independent agents in lockstep, equal in distribution to single trainings, not bit-equal to them), both tested on the 500 test trajectories (C12.test pools them); the experiments of Sec 12.5 use the seed-0 agent (ch12.eval.experiment_seed)."
  params: [ch12.seeds, ch12.eval.experiment_seed]
- id: D11.1
  topic: Simulator, planner and time law (Sec 11.4.1)
  thesis: "V-Rep with ODE at 200 Hz, 50 ms steps; V-Rep's SBL planner; trajectories timed by the Reflexxes Type II library."
  choice: "MuJoCo (the Chapter 9 scene, 50 ms control steps, 200 Hz physics); OMPL 1.7.0's SBL (og.SBL; 2.0.x has none), seeded per query, path shortcut by OMPL's PathSimplifier; ruckig with infinite jerk (time-optimal synchronised trapezoidal profiles, point to point as Reflexxes Type II), at 25% of the joint speed limits and an acceleration of 2/s times that (ours)."
  params: [ch11.planner]
- id: D11.2
  topic: Reading of Algorithm 3
  thesis: "Each step: if m < epsilon use DRL, else let x_e0 = x_e and use SBL from x_e0 to x*; 'a short time transient is imposed between one switch and another'."
  choice: "The planner is re-initialised from the current configuration when control returns to it (Sec 11.1: 'the motion planner is once again initialized') and when the target moves, and its trajectory is followed in between (replanning every step would never let a plan run). A switch is allowed 2 control steps after the previous one (ch11.hold_steps); the first step takes the metric's mode. The joints follow the plan through the velocity loop with qdot*_k = (q*(t_k+1) - q_k) / dt, clipped to the speed limits (the thesis assumes q = q*)."
  params: [ch11.epsilon, ch11.hold_steps]
- id: D11.3
  topic: Planning model and goal configuration
  thesis: "The SBL path is computed without accounting for the obstacles; from the current end-effector pose to the target pose."
  choice: "Joint-space SBL in the joint ranges with no obstacle: every configuration inside the ranges is valid (OMPL's AllValid checker), as in the simulation, where only the obstacles count as collisions (contacts disabled, no floor or self-collision checks). The goal configuration is the damped least-squares position IK of the target (orientation free, Chapter 9's task being a point) from the current configuration, then from home."
  params: [ch11.planner]
- id: D11.4
  topic: Evaluation protocol (Sec 11.4)
  thesis: "500 target positions spanning the workspace, random initial robot configuration and obstacle position, repeated 30 times; policies: experience transfer of Cases 6 and 7 for A and B."
  choice: "The targets are the centres of a 20 x 25 grid over the production line's surface (where Chapter 9's targets are drawn); the initial configuration is uniform over the joint ranges (Chapter 9's 'random initial configuration'); episodes of 360 steps; the same scene seeds for both strategies. A and B deploy the seed-0 runs case{6,7}_from_case2_experience of Chapter 10, trained from the home pose, so random initial poses are outside their training distribution; ch11_start_probe runs the end-to-end policies from home and from the random start on the same scenes (the table under Chapter 11)."
  params: [ch11.protocol, ch11.scenarios, ch11.policy_seed, ch11.start_probe]
- id: D11.5
  topic: Case C's second obstacle and policy
  thesis: "Two obstacles of different shape moving planarly at different heights; the policy trained ex novo on a state with both obstacles."
  choice: "A 0.3 m cube centred 1.75 m high (its bottom 7.5 cm above the forearm at home; the arm meets it when it rises) with Case 6's random planar motion in Case 6's area, beside Case 6's sphere at 1.05 m; state (9.4) plus the cube's position and speed (26 values); d_O = min(d_o1, d_o2) in the reward (9.6); one training of 550 episodes with Chapter 9's settings (seed 0)."
  params: [ch11.obstacle2]
- id: D11.6
  topic: Jitter (C11.jitter)
  thesis: "The hybrid removes the 'jittering' of the end-effector while maintaining position (Fig 11.5)."
  choice: "Quantified per episode as the RMS distance of p_e from its mean over the last 2 s (40 steps), compared per target between the strategies (paired over the same scenes)."
  params: []
- id: D11.7
  topic: Spot welding (Figures 11.6-11.7)
  thesis: "The target advances along a circular path once reached; two obstacles of different shape and behaviour."
  choice: "8 points on a 0.15 m circle about the line's centre, reached at d_t <= 0.05 m; runs of 900 steps (45 s) from home, 10 per strategy; Case C's scene and policy with the cube moving back and forth along y (deterministic) and the sphere at random in the plane."
  params: [ch11.weld]
- id: D11.8
  topic: Artificial Potential Fields (Sec 11.4.3)
  thesis: "The APF approach of [64] (Khatib) with torque compensation from the dynamic model, in the same scenario."
  choice: "Khatib's operational-space attraction with a saturated desired speed, repulsion of every link's closest point within rho0 = 0.3 m (MuJoCo's distance fromto points through the point Jacobians), joint damping and Coriolis compensation from MuJoCo's model, at 200 Hz as joint torques (the velocity loop off); gains ours. Compared with the end-to-end DRL policy in 10 Case C episodes from home; compute per control step from benchmarks/bench_hybrid.py."
  params: [ch11.apf]
- id: D11.9
  topic: Planning times (Figure 11.1)
  thesis: "Mean of 100 simulations with random obstacle and target positions: 0.424 s with the obstacle, 0.008 s without."
  choice: "100 problems (random static sphere in Case 6's area, random target on the line, random start; start and IK goal clear of the sphere), each planned with MuJoCo distance checks per state and without the obstacle; wall times from benchmarks/bench_hybrid.py (never hashed), so the figure comes from benchmarks/results/ch11_time.json."
  params: [ch11.planning_problems, ch11.planning_seed]
- id: D13.1
  topic: The Epson VT6 model and its training (Secs 13.1.1-13.1.3, Figure 13.7)
  thesis: "A V-Rep replica from the original CAD file and data-sheet dynamics; Table 13.1's ranges, speeds and torques; a spherical obstacle moving freely in two directions; 550 training episodes."
  choice: "A MuJoCo MJCF from the public DH table of the VT6-A901S (d1 0.412, a1 0.100, a2 0.420, d4 0.400, d6 0.080 m; joint signs ours, so that j3's 190 deg turn the forearm up), Table 13.1's limits, masses summing to the 40 kg data-sheet weight and capsule radii ours, a 0.12 m tool and a 0.35 m pedestal; Chapter 9's velocity loop. The scene is Chapter 9's scaled to the VT6's reach (x0.63: line 1.4 x 0.25 m, sphere of 0.13 m), the task Case 6's (random target, the sphere at random in a plane, its area scaled); Chapter 9's NAF, reward and 360-step episodes, seed 0."
  params: [ch13.case, ch13.episodes, ch13.seed]
- id: D13.2
  topic: The controller (Epson RC+ on the RC700, the real VT6)
  thesis: "Epson RC+ receives the virtual joint configuration as a string over TCP/IP, decodes it and runs the motion command; trapezoidal velocity profiles, continuous path (Figure 13.4); the real VT6 executes it."
  choice: "A controller emulator (selfconf/replay): an asyncio TCP server taking a SPEL+-style subset (Go/Move JA/P, J streaming strings, CP, Speed/Accel, SpeedS/AccelS, Till, Where, EStop/Reset, Wait) and moving an emulated VT6 at 250 Hz with synchronised trapezoidal profiles, continuous-path blending (the next profile starts when the current one starts decelerating), Table 13.1's limits and an e-stop; joint accelerations 5/s x the speed limits (ours); the bridge sets Speed 50 and Accel 50. No real robot here: the 'real' side is the emulator's; ch13.replay.real_bag takes a real recording instead."
  params: [ch13.bridge]
- id: D13.3
  topic: The bridge and the recordings (Sec 13.2.1)
  thesis: "One thread runs the control algorithm on the virtual robot; another samples the virtual joint configuration and sends it to Epson RC+; real time."
  choice: "The same two threads (selfconf/chapters/ch13/bridge.py); one sample per control step (20 Hz); the pipeline runs them in lock step (the emulator's clock advances by 'Wait 0.05' after each sample) so that the replay repeats byte for byte; clock: wall runs both in real time. No link latency is modelled (latency_steps 0). Both sides are ROS 2 bags (sensor_msgs/JointState; the virtual end effector, target and obstacle as geometry_msgs/PointStamped); virtual joint angles within 1 deg outside Table 13.1 (MuJoCo's soft limits) are clipped before streaming."
  params: [ch13.bridge, ch13.replay]
- id: D13.4
  topic: The spot-welding experiment on the VT6 (Sec 13.2)
  thesis: "The spot-welding example of Sec 11.4.2 with the hybrid algorithm of Chapter 11."
  choice: "One run of 900 steps from home: 8 weld points on a 0.08 m circle about the line's centre, reached at d_t <= 0.03 m; the one sphere of the VT6 scene; Algorithm 3 with Chapter 11's planner and hold-off and epsilon = 0.10 m (Sec 11.4's 0.16 m scaled with the scene)."
  params: [ch13.weld, ch13.epsilon]
- id: D13.5
  topic: Measuring the delay and the fidelity (Sec 13.2.2)
  thesis: "The real end-effector path reproduces the virtual one with a delay of about 0.5 s (Figure 13.8); how it was measured is not said."
  choice: "Both paths from their joint states through the same kinematics; the delay is the lag maximising the normalised cross-correlation of the end-effector velocities (100 Hz grid, 0.1 s smoothing, parabolic refinement); the tracking error is the RMS of |p_real(t) - p_virtual(t - delay)|, also given without alignment."
  params: [ch13.replay]
