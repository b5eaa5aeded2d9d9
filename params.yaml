# Every knob of the replication, named as in the thesis. Validated by selfconf/config.py
# (unknown keys and out-of-range values stop the pipeline with a message naming the key).
# Values marked "ours" are modelling choices the thesis leaves open: see Deviations in thesis_tables.md.

figures_dir: figures
metrics_dir: metrics
data_dir: data

ch2:                       # Figs 2.9-2.11, Eqs (2.22)-(2.30)
  cubic:   {q_i_deg: 0.0, q_f_deg: 30.0, qd_i_deg: 0.0, qd_f_deg: 0.0, t_f: 1.0}
  quintic: {q_i_deg: 0.0, q_f_deg: 30.0, qd_i_deg: 0.0, qd_f_deg: 0.0, qdd_i_deg: 0.0, qdd_f_deg: 0.0, t_f: 1.0}
  tvp:     {q_i_deg: 0.0, q_f_deg: 60.0, qd_c_deg: 66.0, t_f: 1.0}
  n_samples: 1001

ch5:
  smc:                     # Fig 5.1, Eqs (5.2)-(5.6); x0, eta and t_end are ours
    c1_values: [1.0, 10.0]
    K: 1.0
    x0: [1.0, 0.0]
    eta_amplitude: 0.0
    eta_frequency_hz: 0.0
    dt: 1.0e-4
    t_end: 12.0              # c1 = 10 only slides once |c1^2 x1| < K (t ~ 10 s): keep 2 s of sliding

  vga:                     # Case study 1, Sec 5.5.1, Tables 5.1-5.2
    robot:
      a: [1.0, 1.0]
      l: [0.5, 0.5]
      m_l: [50.0, 50.0]
      I_l: [10.0, 10.0]
      J_m: [0.01, 0.01]    # ours (Siciliano's value for the same arm)
      F_v: [0.0, 0.0]
      F_s: [0.0, 0.0]
      k_r_nominal: 100.0
      k_r_min: 1.0
      k_r_start: 50.0
      k_r_period: 10.0     # ours
      gravity: 9.81        # ours: vertical plane
    control:
      dec: {K: [100.0, 100.0], K_P: [100.0, 100.0], K_D: [10.0, 10.0]}
      cen: {K: [100.0, 100.0], K_P: [100.0, 100.0], K_D: [10.0, 10.0]}
      dec_domain: acceleration
      S_lambda: [1.0, 1.0]   # ours
      mu: 0.05               # ours
      friction_model_error: 0.0
      switching: {P_up: 5.0, P_down: 5.0, T_dw: 2.0, sigma0: 2}
      adrc: {omega_o_dec: 300.0, omega_o_cen: 300.0}   # ours
      bumpless: true         # ours: torque-continuous switches (bumpless transfer)
    sim: {dt: 5.0e-4, t_end: 20.0, log_every: 4}
    reference_rad: 10.0
    q0: [0.0, 0.0]

  comau:                   # Case study 2, Sec 5.5.2, Table 5.3, Appendix A
    robot:
      gamma: [0.2973, 10.066, 87.9151, 57.0347, 9.2148, 0.3163,
              190.4790, 66.3430, 20.9745, 14.7050, 4.6565, 8.2911]
      l: [0.65, 0.6576, 0.34]
      J_m: [1.0e-3, 1.0e-3, 1.0e-4]   # ours
      k_r: [100.0, 100.0, 50.0]       # ours
      gravity: 9.81
      gravity_on_gamma4: false        # (A.5) as printed: gamma_4 sin q1 without g (see Deviations)
      zero_pose: upright              # ours: q = 0 upright, so g = -(A.5) (see Deviations)
    control:
      dec: {K: [1000.0, 500.0, 500.0], K_P: [2.5e4, 2.5e4, 2.5e4], K_D: [5.0e3, 5.0e3, 5.0e3]}
      cen: {K: [2.0, 2.0, 2.0], K_P: [200.0, 200.0, 200.0], K_D: [100.0, 100.0, 100.0]}
      dec_domain: torque
      S_lambda: [1.0, 1.0, 1.0]       # ours
      mu: 1.0e-2                      # ours
      friction_model_error: 0.05      # ours: the replica n_hat under-estimates friction by 5%
      switching: {P_up: 150.0, P_down: 0.08, T_dw: 2.0, sigma0: 1}
      adrc: {omega_o_dec: 300.0, omega_o_cen: 300.0}   # ours
      bumpless: true                  # ours: torque-continuous switches (bumpless transfer)
    sim: {dt: 5.0e-5, t_end: 15.0, log_every: 20}
    cruise_factor: 1.5                # ours
    examples:
      ex1: {q0_deg: [12.0, 0.0, 90.0], q_start_deg: [0.0, 0.0, 90.0], q_goal_deg: [90.0, 90.0, 0.0], t_inversion: 13.125}
      ex2: {q0_deg: [12.0, 0.0, 90.0], q_start_deg: [0.0, 0.0, 90.0], q_goal_deg: [90.0, 90.0, 0.0], t_inversion: 7.5}
    profiles:
      qdd_max: [0.0475, 0.0845, 0.19, 0.601, 0.76, 1.35, 3.04, 5.41, 12.2, 48.7]
    sensitivity:
      J_m_scale: [0.5, 2.0]

ch6:                       # Chapter 6: DRL switching block (Sec 6.3-6.4); plant, gains, dt from ch5.comau
  episodes: 500            # Sec 6.4
  costs: [0, 10, 20, 30, 50, 200]   # cost of the centralized structure in (6.17); 10-30: our sweep
  thesis_costs: [0, 50, 200]         # Figs 6.4-6.6 and claim C6.cost
  seeds: [0, 1, 2]
  resume_every: 50         # ours
  reward:                  # (6.17); the scales that normalise each term are ours
    c1: 50.0
    c2: 500.0
    c3: 1000.0
    c4: 100.0
    tau_scale: [1424.1, 412.6, 38.9]     # Smart S2 torque limits of joints 2, 3, 5, N m
    e_scale: [1.5708, 1.5708, 1.5708]    # half of the sampled range, rad
    ed_scale: [2.0071, 3.4907, 6.2832]   # Smart S2 maximum speeds of joints 2, 3, 5, rad/s
    edd_scale: [10.0, 10.0, 10.0]        # rad/s^2
  episode:
    t_final: 5.0           # T_f, Sec 6.4
    decision_dt: 0.05      # 100 decisions of 1000 simulation steps (ch5.comau.sim.dt = 5e-5 s)
    q_range_deg: [[-90.0, 90.0], [-90.0, 90.0], [-90.0, 90.0]]   # ours
    t_m_range: [0.5, 4.5]  # ours (thesis: [0, T_f])
    initial_offset_deg: [12.0, 0.0, 0.0]   # Fig 6.3: q0 - q0* = [pi/15, 0, 0]
    bumpless_transfer: false               # Fig 6.6: a torque peak at each switch
  naf:                     # as ch9.naf (Table 9.1) except the reward scale and buffer (ours)
    learning_rate: 1.0e-3
    learning_rate_final: null   # eta at the end, linear from learning_rate (ours); null: constant
    loss: mse                # Algorithm 2's squared TD error; smooth_l1: Huber (ours)
    gamma: 0.99
    tau: 1.0e-3
    net_arch: [128, 128]
    shared_trunk: true
    batch_size: 128
    buffer_size: 50000     # a whole training: 500 x 100 transitions
    learning_starts: 1000
    gradient_steps: 1
    max_grad_norm: 10.0
    reward_scale: 1.0e-2   # (6.17) is O(10-100) per step
    normalize_input: true
    noise_scale: 1.0
    noise_decay: 0.01
    noise_theta: 0.15
    noise_sigma: 0.2
  validation:
    trajectories:
      fig_6_3: {q0_ref_deg: [0.0, 0.0, 90.0], q_tm_deg: [22.5, 22.5, 0.0], t_m: 2.5, q0_deg: [12.0, 0.0, 90.0], sigma0: 1}
    figure_trajectory: fig_6_3
    n_random: 20           # ours
    seed_offset: 10000
    trace_every: 50
  trend_degree: 3          # Fig 6.4's polynomial trend (degree ours)

ch9:                       # Chapter 9: end-to-end collision avoidance with NAF (Table 9.1, Sec 9.3-9.4)
  episodes: 550
  seeds: [0, 1, 2, 3, 4]
  checkpoint_case: case4   # Figure 9.8: checkpoint every eval.checkpoint_every episodes, 30 tests each
  resume_every: 50         # an interrupted training resumes from its last multiple of this (ours)
  reward: {c1: 1000.0, c2: 200.0, c3: 60.0, delta: 0.1, p: 8.0, d_ref: 0.2, k_r: 2.0}
  scene:                   # sizes Sec 9.3; placements (line_x, path_x, path_z) ours
    line_width: 2.25
    line_depth: 0.4
    line_height: 0.875
    line_x: 0.95
    target_distance: 0.6
    obstacle_radius: 0.25
    obstacle_speed: 0.2
    path_length: 2.25
    path_x: 0.55
    path_z: 0.875            # the target's height (Secs 9.2.3, 10.2; D9.12); was 1.05 (D9.4)
    obstacle_motion: {p_reverse: 0.02, p_stop: 0.01, stop_steps: [5, 30]}   # ours
    obstacle_contacts: false   # the sphere respondable (pushes the arm): D9.13
  env: {n_steps: 360, control_dt: 0.05, physics_dt: 0.005, velocity_gain: 190.0,   # velocity_gain ours (< 1/physics_dt)
        action_bound: 1.0,   # qdot* within +-1 rad/s (speed_limits: each joint's maximum speed; per joint: a list); D9.11
        random_init_range: 1.0}   # random_init draws q0 from this fraction of each joint's range around home (D9.16)
  naf: &ch9_naf             # anchor: ch12.naf inherits it (<<: *ch9_naf)
    learning_rate: 1.0e-3
    learning_rate_final: 1.0e-5   # linear decay of eta over the training (D9.15; null: constant)
    loss: mse                # Algorithm 2's squared TD error; smooth_l1: Huber (ours)
    gamma: 0.99
    tau: 1.0e-3
    net_arch: [128, 128]     # ours
    shared_trunk: true       # one trunk for V, mu and L (ours); false: one each
    batch_size: 128          # ours
    buffer_size: 200000      # a whole training: 550 x 360 transitions
    learning_starts: 1000    # ours
    gradient_steps: 1
    max_grad_norm: 10.0      # ours
    reward_scale: 1.0e-4     # ours: Q targets of O(1) where rewards (9.6) are O(1e3-1e4) per step
    normalize_input: true
    noise_scale: 1.0
    noise_decay: 0.01
    noise_theta: 0.15        # ours
    noise_sigma: 0.2         # ours
  eval: {n_sims: 30, checkpoint_every: 10, converged_after: 300, seed_offset: 10000}
  cases:
    case1: {target: fixed,  obstacle: deterministic, random_init: false}
    case2: {target: fixed,  obstacle: random, random_init: false}
    case3: {target: random, obstacle: deterministic, random_init: false}
    case4: {target: random, obstacle: random, random_init: false}
    case2_random_init: {target: fixed,  obstacle: random, random_init: true}
    case4_random_init: {target: random, obstacle: random, random_init: true}

ch9_ablation:              # Why Chapter 9's agents collide: ch9 with some keys replaced, Case 1 and 4 at ch9's budget
  cases: [case1, case4]
  seeds: [0, 1, 2]
  window: 25               # ours: moving average (episodes) for the best and the late training reward
  chosen: bound_height_lrdecay   # the variant ch9 is (checked); see thesis_tables.md, Chapter 9 ablation
  variants:                # each a nested mapping of ch9 keys, relative to ch9 above (D9.11-D9.15)
    today:                 # the setup before the ablation: full-speed bound, path 0.175 m above the line, constant eta
      {env: {action_bound: speed_limits}, scene: {path_z: 1.05}, naf: {learning_rate_final: null}}
    bound: {scene: {path_z: 1.05}, naf: {learning_rate_final: null}}          # + qdot* within +-1 rad/s
    bound_height: {naf: {learning_rate_final: null}}                          # + the path at the target's height
    bound_height_contacts: {scene: {obstacle_contacts: true}, naf: {learning_rate_final: null}}   # + a respondable sphere
    bound_height_lrdecay: {}                                                  # + eta decaying linearly to 1e-5 (ch9)
    lrdecay: {env: {action_bound: speed_limits}, scene: {path_z: 1.05}}       # today + the decay alone

ch10:                      # Chapter 10: transfer learning; training settings are ch9's
  seeds: [0, 1, 2]         # source run case3_s<seed> -> target seed <seed>
  window: [250, 550]       # Eqs (10.1)-(10.2): episodes 250-550
  learning_starts_after_transfer: 0    # ours: no uniform warm-up once something is transferred
  experience_buffer_size: 400000       # source 198,000 + own 198,000 transitions
  table_10_1: {source: case3, target: case4, modes: [model, experience, both]}
  cases:                   # Sec 10.2, Figure 10.1 (motions: see selfconf/envs/collision_avoidance.py)
    case5: {target: conveyor, obstacle: random, random_init: false, target_speed: 0.15}
    case6: {target: random, obstacle: random_plane, random_init: false, obstacle_area: [0.75, 1.3], obstacle_area_x: 0.8}
    case7: {target: random, obstacle: random_3d, random_init: false, obstacle_area: [0.75, 1.3], obstacle_area_x: 0.8, obstacle_height: [1.05, 1.55]}
  table_10_2:              # new case <- source case of Chapter 9 (Sec 10.2)
    - {case: case5, source: case3}
    - {case: case6, source: case2}
    - {case: case7, source: case2}
  table_10_2_modes: [model, experience]
  table_10_2_seeds: [0, 1]  # ours: Table 10.2's runs (9 trainings per seed; the thesis shows one run)

ch11:                      # Chapter 11: the hybrid dual-mode planner (Algorithm 3) and its evaluation
  epsilon: 0.16            # m, Sec 11.4: DRL drives while m = min_i d_oi < epsilon
  hold_steps: 2            # ours: control steps a mode is kept after a switch ("a short transient")
  policy_seed: 0           # training seed of the deployed policies (Chapter 10 runs, Case C)
  scenarios:               # Sec 11.4: scene (a ch10 case) and policy
    A: {case: case6, policy: case6_from_case2_experience, two_obstacles: false}
    B: {case: case7, policy: case7_from_case2_experience, two_obstacles: false}
    C: {case: case6, policy: ch11, two_obstacles: true}
  obstacle2: {half_size: [0.15, 0.15, 0.15], height: 1.75, motion: random_plane, x: 0.8, path_length: 1.3}
  planner: {time_limit: 2.0, range: 0.0, resolution: 0.005, simplify: true, speed_scale: 0.25, accel_per_s: 2.0,
            ik_tolerance: 0.005, ik_iterations: 300, ik_damping: 0.05}
  protocol: {grid: [20, 25], n_reps: 30, batch: 100, seed_offset: 20000, random_init: true,   # Sec 11.4: 500 targets x 30 repetitions
             shards: [0, 1, 2, 3, 4]}   # ours: 6 repetitions per ch11_eval run (results independent of the split)
  start_probe: {target_every: 5}   # ours (D11.4): end-to-end from home vs the random start, 100 targets, repetition 0's scenes
  weld: {n_points: 8, radius: 0.15, tolerance: 0.05, n_steps: 900, n_runs: 10, seed_offset: 30000,
         obstacle2_motion: deterministic}
  apf: {k_att: 60.0, k_vel: 15.0, k_null: 8.0, eta: 0.6, rho0: 0.3, v_att: 0.5, n_runs: 10, seed_offset: 40000}
  planning_problems: 100   # Figure 11.1
  planning_seed: 1100

ch13:                      # Chapter 13: the Epson VT6 (Table 13.1) and the replay through the controller interface
  episodes: 550            # Sec 13.2 / Figure 13.7
  seed: 0
  resume_every: 50
  case: case6              # the VT6 task: Case 6's random target and planar obstacle, scaled to the VT6 (ours)
  naf: *ch9_naf            # Chapter 9's NAF (Sec 13.2); reward and episodes: ch9's
  scene:                   # ours: Sec 9.3's scene scaled to the VT6's reach, lengths x0.63 (the arms' a2 + d4, 0.82 / 1.31; the Comau's in parentheses); obstacle motion and contacts: ch9.scene's
    line_width: 1.4        # (2.25)
    line_depth: 0.25       # (0.4)
    line_height: 0.875     # kept: the pedestal sets the shoulder under it
    line_x: 0.55           # line centre 0.45 m in front of the shoulder (0.80)
    target_distance: 0.34  # fixed target from the home end-effector (0.60)
    obstacle_radius: 0.13  # (0.25)
    obstacle_speed: 0.2    # kept
    path_length: 1.4       # (2.25)
    path_x: 0.35           # 0.25 m in front of the shoulder (0.40)
    path_z: 0.95           # 0.075 m above the line (0.175): lower, so that the home pose clears the sphere by 0.04 m
  area: {obstacle_area: [0.45, 0.8], obstacle_area_x: 0.5, obstacle_height: [0.95, 1.25]}   # ours: Chapter 10's 1.3 x 0.75 m at x = 0.8 m and heights (1.05, 1.55) m, scaled as the scene
  epsilon: 0.10            # ours: Sec 11.4's 0.16 m scaled with the VT6 scene (x0.63); planner and hold-off: ch11
  weld: {n_points: 8, radius: 0.08, tolerance: 0.03, n_steps: 900, n_runs: 1, seed_offset: 31000,
         obstacle2_motion: deterministic}   # ours, as ch11.weld
  bridge: {host: 127.0.0.1, port: 0, clock: external, stream_every: 1, latency_steps: 0, speed: 50.0, accel: 50.0, settle_s: 10.0}
  replay: {virtual_topic: /virtual/joint_states, real_topic: /real/joint_states, real_bag: "",
           real_joint_names: [],   # the recording's names of J1..J6 in order; []: j1..j6 or by number (joint_1..joint_6)
           rate_hz: 100.0, max_lag_s: 3.0}

ch12:                      # Chapter 12: UR5 teleoperation, NAF (Table 12.1) against MPC (Sec 12.4)
  episodes: 700            # Sec 12.3
  seeds: [0, 1]            # ours: two trainings (the thesis shows one); the experiments use eval.experiment_seed
  resume_every: 50
  reward: {c1: 1000.0, c2: 200.0, c3: 60.0, delta: 0.1, p: 8.0, d_ref: 0.1, k_r: 2.0}   # Table 12.1 (k_r: Eq 9.10)
  env: {n_steps: 360, control_dt: 0.05, physics_dt: 0.005, velocity_gain: 190.0,     # Table 12.1, Sec 12.2.1
        action_bound: 1.0,   # qdot* within +-1 rad/s, as ch9.env (D9.11); the MPC keeps the UR5's speed limits
        random_init_range: 1.0}   # as ch9.env (the UR5's episodes start at home: unused)
  naf:                     # ch9.naf (Table 9.1, eta's decay D9.15) but for the replay capacity
    <<: *ch9_naf
    buffer_size: 252000    # a whole training (700 x 360)
  scene:                   # ours (Figures 12.1-12.2 give no sizes): robot frame, z up, operator at +y
    pedestal_height: 0.25
    table_size: [1.6, 1.2]
    table_centre: [0.0, 0.25]
    box_centre: [0.0, 0.42]
    box_size: [0.20, 0.16, 0.30]
  operator:                # the generated operator data set (selfconf/chapters/ch12/operator.py)
    topic: /arm_tracker/hand   # geometry_msgs/PointStamped in the bags (ours)
    frame_id: base         # header.frame_id: the robot frame O-xyz
    rate_hz: 20.0          # one point per control step (50 ms)
    bounds: [[-0.57, 0.53], [-0.15, 0.60], [-0.23, 0.72]]   # Sec 12.3
    idle_s: 5.0            # Sec 12.3
    train_points: 447500   # Sec 12.3
    train_recordings: 250  # ours: recordings the training set is split into
    n_test: 500            # Sec 12.3.1
    test_steps: 800        # Sec 12.3.1: 40 s
    n_experiments: 25      # Table 12.2
    n_fast: 25             # Set 2 (ours: as many as Set 1)
    fast_factor: 2.0       # ours: Set 2's reference is about twice as fast
    sweep_s: [2.5, 4.5]    # ours: duration of one left-right sweep, s
    tremor_m: 0.002        # ours: RMS of the hand tremor, m
    tremor_hz: [8.0, 12.0] # ours: physiological tremor band
    seed: 1212
  mpc:                     # Sec 12.4 (N = 20); the rest ours
    horizon: 20
    spheres:               # (12.5d): link, offset x, y, z in its frame, radius (m); cover ur5.CAPSULES
      - [0, 0.0, 0.0, 0.02, 0.135]            # shoulder
      - [1, -0.0829, 0.0, 0.13585, 0.143]     # upper arm
      - [1, -0.3421, 0.0, 0.13585, 0.143]
      - [2, -0.0798, 0.0, 0.01615, 0.1249]    # forearm
      - [2, -0.31245, 0.0, 0.01615, 0.1249]
      - [3, 0.0, -0.047325, 0.054575, 0.1173] # wrist 1 and 2
      - [5, 0.0, 0.0, 0.04115, 0.0812]        # wrist 3
    qpsol: qpoases
    sqp_iterations: 3
    speed_window: 3
  eval: {n_test: 500, first_steps: 360, batch: 100, experiment_seed: 0}

report:
  reference: data/reference/thesis_values.yaml
  claims: data/reference/claims.yaml
  deviations: data/reference/deviations.yaml
  output: thesis_tables.md
