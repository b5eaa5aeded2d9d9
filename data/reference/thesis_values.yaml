# The thesis' own numbers, transcribed from shared/thesis/thesis.md (never computed).
#
# One entry per numeric table, keyed table_<chapter>_<n> (Appendix A: table_A_1). Each entry has
# `source` (table number and section), `title` (the caption as printed) and the values.
# Conventions:
#   - per-joint cells are lists over joints 1..n; null where the thesis prints '–';
#   - numbers are stored unscaled: a table printed in units of 1e4 (Tables 12.2, 12.3) is stored
#     as the plain value (-1.70 x 10^4 -> -1.70e+4), and `scale_printed` records the printed factor;
#   - percentages are stored as printed (7.86 means 7.86 %);
#   - exponents are written with a sign (1.0e+4), because YAML 1.1 reads "1e4" as a string.
# Every number is checked against claims.yaml by tests/test_report.py where claims.yaml repeats it.

table_5_1:
  source: "Table 5.1, Sec 5.5.1 (Case study 1: Variable Gear Actuators)"
  title: "Planar 2 DoF Robot Parameters"
  a_m: [1.0, 1.0]
  l_m: [0.5, 0.5]
  m_l_kg: [50.0, 50.0]
  I_l_kg_m2: [10.0, 10.0]
  k_r_range: [[1.0, 100.0], [1.0, 100.0]]   # printed "[1; 100]" for k_r1 and k_r2

table_5_2:
  source: "Table 5.2, Sec 5.5.1 (Case study 1)"
  title: "Control Parameters for Case Study 1"
  dec: {K: [100.0, 100.0], K_P: [100.0, 100.0], K_D: [10.0, 10.0]}   # sigma = 1
  cen: {K: [100.0, 100.0], K_P: [100.0, 100.0], K_D: [10.0, 10.0]}   # sigma = 2

table_5_3:
  source: "Table 5.3, Sec 5.5.2 (Case study 2: Comau Smart3-S2)"
  title: "Control Parameters for Case Study 2"
  dec: {K: [1000.0, 500.0, 500.0], K_P: [2.5e+4, 2.5e+4, 2.5e+4], K_D: [5.0e+3, 5.0e+3, 5.0e+3]}
  cen: {K: [2.0, 2.0, 2.0], K_P: [200.0, 200.0, 200.0], K_D: [100.0, 100.0, 100.0]}

table_5_4:
  source: "Table 5.4, Sec 5.5.2 (Example 1)"
  title: "Result comparison with ISM control for Example 1"
  rows:
    sw:
      e_rms: [0.0177, 0.0007, 0.0006]
      tau_rms: [206.30, 122.92, 9.2403]
      eta1_rms: [141.65, 126.95, 6.917]
      eta2_rms: [0.2375, 0.2615, 0.2346]
    dec:
      e_rms: [0.0176, 0.00036, 0.00003]
      tau_rms: [208.031, 123.00, 9.2396]
      eta1_rms: [146.22, 120.47, 7.988]
      eta2_rms: [null, null, null]
    cen:
      e_rms: [0.0270, 0.00085, 0.00085]
      tau_rms: [171.76, 122.48, 8.167]
      eta1_rms: [null, null, null]
      eta2_rms: [0.407, 0.336, 0.33]

table_5_5:
  source: "Table 5.5, Sec 5.5.3 (Results)"
  title: "Percentage improvements obtained with the proposed switched approach for different velocity profiles"
  # d_eta1_pct = improvement of switched over decentralized-only, d_eta2_pct over centralized-only.
  rows:
    - {qdd_max: 0.0475, eta1_dec: 206.0, eta1_sw: 190.0, d_eta1_pct: 7.86, eta2_cen: 0.291, eta2_sw: 0.169, d_eta2_pct: 42.1}
    - {qdd_max: 0.0845, eta1_dec: 236.0, eta1_sw: 218.0, d_eta1_pct: 7.88, eta2_cen: 0.339, eta2_sw: 0.168, d_eta2_pct: 50.5}
    - {qdd_max: 0.19, eta1_dec: 286.0, eta1_sw: 264.0, d_eta1_pct: 7.85, eta2_cen: 0.42, eta2_sw: 0.167, d_eta2_pct: 60.4}
    - {qdd_max: 0.601, eta1_dec: 84.3, eta1_sw: 64.7, d_eta1_pct: 23.2, eta2_cen: 0.206, eta2_sw: 0.157, d_eta2_pct: 23.7}
    - {qdd_max: 0.76, eta1_dec: 133.0, eta1_sw: 92.6, d_eta1_pct: 30.5, eta2_cen: 0.357, eta2_sw: 0.166, d_eta2_pct: 53.4}
    - {qdd_max: 1.35, eta1_dec: 101.0, eta1_sw: 79.5, d_eta1_pct: 21.7, eta2_cen: 0.374, eta2_sw: 0.146, d_eta2_pct: 61.0}
    - {qdd_max: 3.04, eta1_dec: 134.0, eta1_sw: 121.0, d_eta1_pct: 9.98, eta2_cen: 0.871, eta2_sw: 0.787, d_eta2_pct: 9.6}
    - {qdd_max: 5.41, eta1_dec: 142.0, eta1_sw: 113.0, d_eta1_pct: 20.4, eta2_cen: 0.849, eta2_sw: 0.819, d_eta2_pct: 3.48}
    - {qdd_max: 12.2, eta1_dec: 128.0, eta1_sw: 117.0, d_eta1_pct: 9.07, eta2_cen: 0.532, eta2_sw: 0.399, d_eta2_pct: 24.9}
    - {qdd_max: 48.7, eta1_dec: 211.0, eta1_sw: 190.0, d_eta1_pct: 10.4, eta2_cen: 0.744, eta2_sw: 0.17, d_eta2_pct: 77.1}
  # The means are stated in the text of Sec 5.5.3, not printed in the table. The printed column
  # means are 14.884 and 40.618 (rounding of the printed rows).
  mean_d_eta1_pct: 14.873
  mean_d_eta2_pct: 40.612

table_5_6:
  source: "Table 5.6, Sec 5.6 (Comparison with ADRC; printed at the end of Sec 5.5.3), Case study 2 Example 1"
  title: "Result comparison with ADRC"
  rows:
    sw:
      e_rms: [0.0182, 0.0026, 0.0001]
      tau_rms: [206.57, 122.75, 9.358]
      eta1_rms: [80.881, 63.850, 3.914]
      eta2_rms: [0.096, 0.101, 0.204]
    dec:
      e_rms: [0.0180, 0.0024, 0.00016]
      tau_rms: [207.76, 122.95, 9.355]
      eta1_rms: [85.436, 60.974, 4.421]
      eta2_rms: [null, null, null]
    cen:
      e_rms: [0.0270, 0.0013, 0.0027]
      tau_rms: [180.01, 122.79, 8.244]
      eta1_rms: [null, null, null]
      eta2_rms: [0.578, 0.007, 1.756]

table_9_1:
  source: "Table 9.1, Sec 9.3 (hyperparameters of Sec 9.2.4)"
  title: "Hyperparameter values for the experiments"
  n_time_steps: 360
  time_step_ms: 50
  c_1: 1000
  c_2: 200
  c_3: 60
  delta: 0.1
  p: 8
  d_ref: 0.2
  k_r: 2
  discount_gamma: 0.99
  update_tau: 0.001
  learning_rate_eta: 0.001
  noise_type: "Ornstein-Uhlenbeck"
  noise_decay_factor: 0.01
  noise_scale: 1

table_9_2:
  source: "Table 9.2, Sec 9.4.1"
  title: "Values for average converged reward function and tracking error."
  reward: {case1: -6.0566e+3, case2: -8.9794e+3, case3: -1.2454e+4, case4: -1.3873e+4}
  rms_dt_m: {case1: 0.1217, case2: 0.1567, case3: 0.1766, case4: 0.1908}

table_10_1:
  source: "Table 10.1, Sec 10.1 (Case 3 -> Case 4)"
  title: "Values of average cumulative reward and average RMS of the target distance for different types of training. Variations with respect to the ex-novo training are computed according to (10.1) and (10.2)."
  reward: {ex_novo: -1.387e+4, model: -5.22e+4, experience: -8.627e+3, both: -1.5635e+4}
  rms_dt_m: {ex_novo: 0.1659, model: 0.3424, experience: 0.143, both: 0.2098}
  d_reward_pct: {model: -276.28, experience: 37.81, both: -12.69}
  # d_rms_dt_pct of experience (13.32) implies RMS 0.1438; the table prints 0.143 (13.80% from it).
  d_rms_dt_pct: {model: -106.36, experience: 13.32, both: -26.46}

table_10_2:
  source: "Table 10.2, Sec 10.2 (Transfer learning for scalability)"
  title: "Effects of transfer learning on cumulative reward functions in case of increased complexity in scenarios."
  reward:
    case5: {ex_novo: -1.24e+4, model: -2.83e+4, experience: -8.85e+3}
    case6: {ex_novo: -2.52e+4, model: -1.65e+4, experience: -9.05e+3}
    case7: {ex_novo: -3.95e+4, model: -5.05e+4, experience: -1.184e+4}
  d_reward_pct:
    case5: {model: -127.09, experience: 29.35}
    case6: {model: 34.56, experience: 64.13}
    case7: {model: -27.691, experience: 70.054}

table_12_1:
  source: "Table 12.1, Sec 12.2 (UR5 teleoperation)"
  title: "DRL hyperparameter values"
  n_time_steps: 360
  time_step_ms: 50
  c_1: 1000
  c_2: 200
  c_3: 60
  delta_T: 0.1
  g: 8
  delta_O: 0.1
  discount_gamma: 0.99
  update_tau: 0.001
  learning_rate: 0.001
  noise_type: "Ornstein-Uhlenbeck"
  noise_decay_factor: 0.01
  noise_scale: 1

table_12_2:
  source: "Table 12.2, Sec 12.5.1"
  title: "Performance of DRL and MPC algorithms for 25 real-time experiments with a duration of 40 s: R_n (left) and R-hat_n (right)"
  scale_printed: 1.0e+4
  drl: {R_n: -1.70e+4, R_n_std: 0.22e+4, Rhat_n: -2.24e+4, Rhat_n_std: 0.32e+4}
  mpc: {R_n: -1.84e+4, R_n_std: 0.25e+4, Rhat_n: -2.48e+4, Rhat_n_std: 0.32e+4}

table_12_3:
  source: "Table 12.3, Sec 12.5.2"
  title: "Performance of DRL and MPC algorithms for real-time experiments with a duration of 40 s and with reference mutually recorded (Set 1 and Set 2): R_n (left) and R-hat_n (right)"
  scale_printed: 1.0e+4
  set1:   # DRL real-time, MPC on the recorded reference
    drl: {R_n: -1.91e+4, Rhat_n: -2.54e+4}
    mpc: {R_n: -2.13e+4, Rhat_n: -2.85e+4}
  set2:   # MPC real-time, DRL on the recorded reference
    drl: {R_n: -3.91e+4, Rhat_n: -5.40e+4}
    mpc: {R_n: -4.16e+4, Rhat_n: -6.17e+4}

table_13_1:
  source: "Table 13.1, Sec 13.1.1 (Epson VT6)"
  title: "Epson VT6 joint specifications"
  position_range_deg: [[-170, 170], [-160, 65], [-51, 190], [-200, 200], [-125, 125], [-360, 360]]
  velocity_max_deg_s: [166.2, 122.2, 118.8, 271.4, 296.8, 293.2]   # printed as +/- values
  torque_max_Nm: [50, 50, 50, 12, 12, 7]

table_A_1:
  source: "Table A.1, Appendix A (Comau Smart3-S2 planar model, from [57, 58])"
  title: "Estimated values for dynamical parameters"
  # gamma_1..gamma_12; gamma_7..gamma_12 are F_s1, F_v1, F_s2, F_v2, F_s3, F_v3.
  gamma: [0.2973, 10.066, 87.9151, 57.0347, 9.2148, 0.3163,
          190.4790, 66.3430, 20.9745, 14.7050, 4.6565, 8.2911]
  expression:
    - "m_3 l_c3^2 + I_3"
    - "I_3 + m_3 (l_1^2 + l_c3^2) + I_2 + m_2 l_c2^2"
    - "I_3 + m_3 (l_1^2 + l_2^2 + l_c3^2) + I_2 + m_2 (l_1^2 + l_c2^2) + I_1 + m_1 l_c1^2"
    - "m_1 l_c1 + m_2 l_c2 + m_3 l_1"
    - "m_2 l_c2 + m_3 l_2"
    - "m_3 l_c3"
    - "F_s1"
    - "F_v1"
    - "F_s2"
    - "F_v2"
    - "F_s3"
    - "F_v3"
  link_lengths_m: [0.65, 0.6576, 0.34]   # l_1, l_2, l_3 from the text of Appendix A, not the table
