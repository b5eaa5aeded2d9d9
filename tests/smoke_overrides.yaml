# The smoke configuration: params.yaml with these keys replaced. Same stages, same code path,
# tiny budgets. Used by the pipeline integration tests (never written over the repo's params.yaml).
ch2:
  n_samples: 101
ch5:
  smc: {t_end: 2.0}
  vga:
    sim: {t_end: 5.0, log_every: 20}
  comau:
    sim: {t_end: 3.0, log_every: 100}
    examples:
      ex1: {t_inversion: 2.625}
      ex2: {t_inversion: 1.5}
    profiles: {qdd_max: [0.5, 12.2]}
    sensitivity: {J_m_scale: [2.0]}
ch9:
  episodes: 3
  resume_every: 1
  seeds: [0]
  env: {n_steps: 20}
  naf: {net_arch: [32, 32], batch_size: 16, buffer_size: 1000, learning_starts: 10}
  eval: {n_sims: 2, checkpoint_every: 1, converged_after: 1}
ch9_ablation:              # a population of two members per variant
  cases: [case1]
  seeds: [0, 1]
  window: 2
ch6:
  episodes: 3
  costs: [0, 20, 50]
  thesis_costs: [0, 50]
  seeds: [0]
  resume_every: 1
  naf: {net_arch: [32, 32], batch_size: 16, buffer_size: 1000, learning_starts: 10}
  validation: {n_random: 2}
ch10:
  seeds: [0]
  window: [2, 3]
  experience_buffer_size: 2000
  table_10_2_seeds: [0]
ch11:
  protocol: {grid: [2, 2], n_reps: 2, batch: 4, shards: [0, 1]}
  weld: {n_runs: 1, n_steps: 40}
  apf: {n_runs: 1}
  planning_problems: 3
ch13:
  episodes: 3
  naf: {net_arch: [32, 32], batch_size: 16, buffer_size: 1000, learning_starts: 10}   # as ch9's above
  resume_every: 1
  weld: {n_steps: 40}
ch12:
  episodes: 3
  resume_every: 1
  env: {n_steps: 40}
  naf: {net_arch: [32, 32], batch_size: 16, buffer_size: 1000, learning_starts: 10}
  operator: {idle_s: 1.0, train_points: 1200, train_recordings: 4, n_test: 3, test_steps: 60, n_experiments: 2, n_fast: 2}
  mpc: {sqp_iterations: 1}
  eval: {n_test: 3, first_steps: 30, batch: 2}
