# The stage graph: the only pipeline definition. Paths come from params.yaml (figures_dir,
# metrics_dir, data_dir); each stage tracks only the params keys it reads and the library
# packages it imports. Metrics, figures and thesis_tables.md are git-tracked (cache: false).
stages:
  ch2_trajectories:
    cmd: python pipeline/ch2_trajectories.py
    deps:
      - pipeline/ch2_trajectories.py
      - selfconf/control/trajectories.py
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/report/plotting.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/control/__init__.py
      - selfconf/errors.py
      - selfconf/report/__init__.py
    params:
      - ch2
    metrics:
      - ${metrics_dir}/ch2_trajectories.json:
          cache: false
    outs:
      - ${figures_dir}/fig_2_9.png:
          cache: false
      - ${figures_dir}/fig_2_10.png:
          cache: false
      - ${figures_dir}/fig_2_11.png:
          cache: false

  ch5_smc:
    cmd: python pipeline/ch5_smc.py
    deps:
      - pipeline/ch5_smc.py
      - selfconf/chapters/ch05/smc_example.py
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/report/plotting.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/control/__init__.py
      - selfconf/errors.py
      - selfconf/report/__init__.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch05/__init__.py
    params:
      - ch5.smc
    metrics:
      - ${metrics_dir}/ch5_smc.json:
          cache: false
    outs:
      - ${figures_dir}/fig_5_1.png:
          cache: false

  ch5_vga:
    cmd: python pipeline/ch5_vga.py
    deps:
      - pipeline/ch5_vga.py
      - selfconf/control
      - selfconf/robots
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/chapters/ch05/figures.py
      - selfconf/report/plotting.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/errors.py
      - selfconf/report/__init__.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch05/__init__.py
      - selfconf/chapters/ch05/experiments.py
    params:
      - ch5.vga
    outs:
      - ${data_dir}/ch5/vga.npz
      - ${figures_dir}/fig_5_4.png:
          cache: false
      - ${figures_dir}/fig_5_5.png:
          cache: false
      - ${figures_dir}/fig_5_6.png:
          cache: false
    metrics:
      - ${metrics_dir}/ch5_vga.json:
          cache: false

  ch5_comau:
    cmd: python pipeline/ch5_comau.py
    deps:
      - pipeline/ch5_comau.py
      - selfconf/control
      - selfconf/robots
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/chapters/ch05/figures.py
      - selfconf/report/plotting.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/errors.py
      - selfconf/report/__init__.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch05/__init__.py
      - selfconf/chapters/ch05/experiments.py
    params:
      - ch5.comau.robot
      - ch5.comau.control
      - ch5.comau.sim
      - ch5.comau.cruise_factor
      - ch5.comau.examples
    outs:
      - ${data_dir}/ch5/comau_ex1_sw.npz
      - ${data_dir}/ch5/comau_ex2_sw.npz
      - ${figures_dir}/fig_5_7.png:
          cache: false
      - ${figures_dir}/fig_5_8.png:
          cache: false
      - ${figures_dir}/fig_5_9.png:
          cache: false
      - ${figures_dir}/fig_5_10.png:
          cache: false
      - ${figures_dir}/fig_5_11.png:
          cache: false
      - ${figures_dir}/fig_5_12.png:
          cache: false
      - ${figures_dir}/fig_5_13.png:
          cache: false
    metrics:
      - ${metrics_dir}/ch5_comau.json:
          cache: false

  ch5_profiles:
    cmd: python pipeline/ch5_profiles.py
    deps:
      - pipeline/ch5_profiles.py
      - selfconf/control
      - selfconf/robots
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/chapters/ch05/figures.py
      - selfconf/report/plotting.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/errors.py
      - selfconf/report/__init__.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch05/__init__.py
      - selfconf/chapters/ch05/experiments.py
    params:
      - ch5.comau.robot
      - ch5.comau.control
      - ch5.comau.sim
      - ch5.comau.cruise_factor
      - ch5.comau.examples
      - ch5.comau.profiles
    outs:
      - ${figures_dir}/fig_5_14.png:
          cache: false
    metrics:
      - ${metrics_dir}/ch5_profiles.json:
          cache: false

  ch5_adrc:
    cmd: python pipeline/ch5_adrc.py
    deps:
      - pipeline/ch5_adrc.py
      - selfconf/control
      - selfconf/robots
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/errors.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch05/__init__.py
      - selfconf/chapters/ch05/experiments.py
    params:
      - ch5.comau.robot
      - ch5.comau.control
      - ch5.comau.sim
      - ch5.comau.cruise_factor
      - ch5.comau.examples
    metrics:
      - ${metrics_dir}/ch5_adrc.json:
          cache: false

  ch5_sensitivity:
    cmd: python pipeline/ch5_sensitivity.py
    deps:
      - pipeline/ch5_sensitivity.py
      - selfconf/control
      - selfconf/robots
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/errors.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch05/__init__.py
      - selfconf/chapters/ch05/experiments.py
    params:
      - ch5.comau
    metrics:
      - ${metrics_dir}/ch5_sensitivity.json:
          cache: false

  ch6_train:
    # training: make verify re-derives every stage but these from the shipped policies;
    # population: a cost's seeds train as one population (selfconf.rl.population), run seed-major
    meta: {training: true, population: true}
    matrix:
      cost: ${ch6.costs}
      seed: ${ch6.seeds}
    cmd: python pipeline/ch6_train.py --cost ${item.cost} --seed ${item.seed}
    deps:
      - pipeline/ch6_train.py
      - pipeline/_run_args.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/chapters/ch06/specs.py
      - selfconf/envs/ism_switching.py
      - selfconf/envs/gym_adapter.py
      - selfconf/control/switched.py
      - selfconf/control/cases.py
      - selfconf/control/trajectories.py
      - selfconf/robots/planar.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/control/__init__.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch06/__init__.py
      - selfconf/chapters/ch06/population.py
      - selfconf/rl/population.py
      - selfconf/rl/streams.py
    params:
      - ch6.seeds
      - ch5.comau.robot
      - ch5.comau.control
      - ch5.comau.sim.dt
      - ch5.comau.cruise_factor
      - ch6.episodes
      - ch6.reward
      - ch6.episode
      - ch6.naf
    outs:
      - ${data_dir}/ch6/train/cost${item.cost}_s${item.seed}:
          cache: false
      - ${data_dir}/ch6/models/cost${item.cost}_s${item.seed}

  ch6_eval:
    matrix:
      cost: ${ch6.costs}
      seed: ${ch6.seeds}
    cmd: python pipeline/ch6_eval.py --cost ${item.cost} --seed ${item.seed}
    deps:
      - pipeline/ch6_eval.py
      - pipeline/_run_args.py
      - ${data_dir}/ch6/train/cost${item.cost}_s${item.seed}
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/chapters/ch06/specs.py
      - selfconf/envs/ism_switching.py
      - selfconf/envs/gym_adapter.py
      - selfconf/control/switched.py
      - selfconf/control/cases.py
      - selfconf/control/trajectories.py
      - selfconf/robots/planar.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/control/__init__.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch06/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch5.comau.robot
      - ch5.comau.control
      - ch5.comau.sim.dt
      - ch5.comau.cruise_factor
      - ch6.episodes
      - ch6.reward
      - ch6.episode
      - ch6.naf
      - ch6.validation
    outs:
      - ${data_dir}/ch6/eval/cost${item.cost}_s${item.seed}.json:
          cache: false
      - ${data_dir}/ch6/eval/cost${item.cost}_s${item.seed}.npz:
          cache: false

  ch6_summary:
    cmd: python pipeline/ch6_summary.py
    deps:
      - pipeline/ch6_summary.py
      - ${data_dir}/ch6/train
      - ${data_dir}/ch6/eval
      - selfconf/chapters/ch06/summary.py
      - selfconf/chapters/ch06/figures.py
      - selfconf/report/stats.py
      - selfconf/report/plotting.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/chapters/ch06/specs.py
      - selfconf/envs/ism_switching.py
      - selfconf/envs/gym_adapter.py
      - selfconf/control/switched.py
      - selfconf/control/cases.py
      - selfconf/control/trajectories.py
      - selfconf/robots/planar.py
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/control/__init__.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/report/__init__.py
      - selfconf/rl/__init__.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch06/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch5.comau
      - ch6
    metrics:
      - ${metrics_dir}/ch6.json:
          cache: false
    outs:
      - ${figures_dir}/fig_6_3.png:
          cache: false
      - ${figures_dir}/fig_6_4.png:
          cache: false
      - ${figures_dir}/fig_6_5.png:
          cache: false
      - ${figures_dir}/fig_6_6.png:
          cache: false
      - ${figures_dir}/fig_6_sweep.png:
          cache: false

  ch9_reward_surfaces:
    cmd: python pipeline/ch9_reward_surfaces.py
    deps:
      - pipeline/ch9_reward_surfaces.py
      - selfconf/envs/reward.py
      - selfconf/chapters/ch09/figures.py
      - selfconf/report/plotting.py
      - selfconf/config.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/envs/__init__.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/report/__init__.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
    params:
      - ch9.reward
      - ch9.scene.obstacle_radius
    outs:
      - ${figures_dir}/fig_9_1.png:
          cache: false
      - ${figures_dir}/fig_9_2.png:
          cache: false

  # The expensive Chapter 9 stages track exact files, not folders: a new chapter's code does not
  # retrain them. A run is trained in its case's population over ch9.seeds (pipeline/ch9_train.py),
  # so the seeds are a parameter of every run.
  ch9_train:
    meta: {training: true, population: true}   # a case's seeds train as one population
    matrix:
      case: [case1, case2, case3, case4, case2_random_init, case4_random_init]
      seed: ${ch9.seeds}
    cmd: python pipeline/ch9_train.py --case ${item.case} --seed ${item.seed}
    deps:
      - pipeline/ch9_train.py
      - pipeline/_run_args.py
      - selfconf/chapters/ch09/population.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/envs/actions.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/envs/__init__.py
      - selfconf/errors.py
      - selfconf/rl/__init__.py
      - selfconf/robots/__init__.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/rl/population.py
      - selfconf/rl/streams.py
    params:
      - ch9.seeds
      - ch9.episodes
      - ch9.checkpoint_case
      - ch9.reward
      - ch9.scene
      - ch9.env
      - ch9.naf
      - ch9.eval.checkpoint_every
      - ch9.cases.${item.case}
    outs:
      - ${data_dir}/ch9/train/${item.case}_s${item.seed}:
          cache: false
      - ${data_dir}/ch9/models/${item.case}_s${item.seed}

  ch9_eval:
    matrix:
      case: [case1, case2, case3, case4, case2_random_init, case4_random_init]
      seed: ${ch9.seeds}
    cmd: python pipeline/ch9_eval.py --case ${item.case} --seed ${item.seed}
    deps:
      - pipeline/ch9_eval.py
      - pipeline/_run_args.py
      - ${data_dir}/ch9/train/${item.case}_s${item.seed}
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - selfconf/envs/reward.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/rl/noise.py
      - selfconf/robots/__init__.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.episodes
      - ch9.reward
      - ch9.scene
      - ch9.env
      - ch9.naf
      - ch9.cases.${item.case}
      - ch9.eval.n_sims
      - ch9.eval.seed_offset
    outs:
      - ${data_dir}/ch9/eval/${item.case}_s${item.seed}.json:
          cache: false
      - ${data_dir}/ch9/eval/${item.case}_s${item.seed}.npz:
          cache: false

  ch9_summary:
    cmd: python pipeline/ch9_summary.py
    deps:
      - pipeline/ch9_summary.py
      - ${data_dir}/ch9/train
      - ${data_dir}/ch9/eval
      - selfconf/chapters/ch09/summary.py
      - selfconf/chapters/ch09/figures.py
      - selfconf/report/stats.py
      - selfconf/report/plotting.py
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/report/__init__.py
      - selfconf/rl/__init__.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9
    metrics:
      - ${metrics_dir}/ch9.json:
          cache: false
    outs:
      - ${figures_dir}/fig_9_4.png:
          cache: false
      - ${figures_dir}/fig_9_5.png:
          cache: false
      - ${figures_dir}/fig_9_6.png:
          cache: false
      - ${figures_dir}/fig_9_7.png:
          cache: false
      - ${figures_dir}/fig_9_8.png:
          cache: false
      - ${figures_dir}/fig_9_9.png:
          cache: false

  # The ablation of why the Chapter 9 agent collides (params.yaml ch9_ablation): per variant, every
  # case x seed trained as one population of NAF agents (ch9_ablation), then Chapter 9's tests of
  # each (ch9_ablation_eval: a change in the tests re-tests without retraining). Weights, training
  # logs and test results are git-tracked; SB3's model.zip and replay buffers are written beside
  # them but not tracked.
  ch9_ablation:
    meta: {training: true}
    matrix:
      variant: ${ch9_ablation.variants}
    cmd: python pipeline/ch9_ablation.py --variant ${item.variant}
    deps:
      - pipeline/ch9_ablation.py
      - selfconf/chapters/ch09/ablation.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/envs/actions.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/envs/__init__.py
      - selfconf/errors.py
      - selfconf/rl/__init__.py
      - selfconf/robots/__init__.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.episodes
      - ch9.reward
      - ch9.scene
      - ch9.env
      - ch9.naf
      - ch9.cases
      - ch9_ablation.cases
      - ch9_ablation.seeds
      - ch9_ablation.variants.${item.variant}
    outs:
      - ${data_dir}/ch9_ablation/${item.variant}/train:
          cache: false

  ch9_ablation_eval:
    matrix:
      variant: ${ch9_ablation.variants}
    cmd: python pipeline/ch9_ablation_eval.py --variant ${item.variant}
    deps:
      - pipeline/ch9_ablation_eval.py
      - ${data_dir}/ch9_ablation/${item.variant}/train
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/chapters/ch09/ablation.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/rl/runs.py
      - selfconf/rl/training.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/rl/streams.py
    params:
      - ch9.episodes
      - ch9.reward
      - ch9.scene
      - ch9.env
      - ch9.naf
      - ch9.eval.n_sims
      - ch9.eval.seed_offset
      - ch9.cases
      - ch9_ablation.cases
      - ch9_ablation.seeds
      - ch9_ablation.variants.${item.variant}
    outs:
      - ${data_dir}/ch9_ablation/${item.variant}/eval:
          cache: false

  ch9_ablation_summary:
    cmd: python pipeline/ch9_ablation_summary.py
    deps:
      - pipeline/ch9_ablation_summary.py
      - ${data_dir}/ch9_ablation
      - selfconf/chapters/ch09/ablation_report.py
      - selfconf/report/stats.py
      - selfconf/report/plotting.py
      - selfconf/chapters/ch09/ablation.py
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/report/__init__.py
      - selfconf/report/claims.py
      - selfconf/report/freshness.py
      - selfconf/thesis_tables.py
      - selfconf/chapters/ch10/verdicts.py
      - selfconf/chapters/ch11/verdicts.py
      - selfconf/chapters/ch12/verdicts.py
      - selfconf/chapters/ch13/verdicts.py
      - selfconf/chapters/ch02/verdicts.py
      - selfconf/chapters/ch05/verdicts.py
      - selfconf/chapters/ch06/verdicts.py
      - selfconf/chapters/ch09/verdicts.py
      - selfconf/rl/__init__.py
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/report/markdown.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9_ablation
      - ch9.episodes
      - ch9.eval.converged_after
      - ch9.eval.n_sims
    metrics:
      - ${metrics_dir}/ch9_ablation.json:
          cache: false
    outs:
      - ${figures_dir}/fig_9_ablation.png:
          cache: false

  ch9_render:
    cmd: python pipeline/ch9_render.py --case ${ch9.checkpoint_case} --seed ${ch9.seeds[0]}
    deps:
      - pipeline/ch9_render.py
      - pipeline/_run_args.py
      - ${data_dir}/ch9/train/${ch9.checkpoint_case}_s${ch9.seeds[0]}
      - selfconf/rl/training.py
      - selfconf/envs/reward.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/chapters/ch09/figures.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/report/__init__.py
      - selfconf/report/plotting.py
      - selfconf/rl/__init__.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/robots/__init__.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.eval.seed_offset
    outs:
      - ${figures_dir}/fig_9_10.png:
          cache: false

  # A mode's seeds train as one population (pipeline/ch10_transfer.py), member k from source run
  # <source>_s<k's seed>: each stage reads every seed's source, so it depends on the whole of
  # data/ch9/train (its order after every source; its own source's models as well), and ch10.seeds
  # is a parameter of every run.
  ch10_transfer:
    meta: {training: true, population: true}   # a mode's seeds train as one population
    matrix:
      mode: ${ch10.table_10_1.modes}
      seed: ${ch10.seeds}
    cmd: python pipeline/ch10_transfer.py --mode ${item.mode} --seed ${item.seed}
    deps:
      - pipeline/ch10_transfer.py
      - pipeline/_run_args.py
      - ${data_dir}/ch9/train
      - ${data_dir}/ch9/models/${ch10.table_10_1.source}_s${item.seed}
      - selfconf/chapters/ch10/population.py
      - selfconf/rl/population.py
      - selfconf/chapters/ch10/transfer.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/robots/__init__.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/chapters/ch10/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.episodes
      - ch9.resume_every
      - ch9.reward
      - ch9.scene
      - ch9.env
      - ch9.naf
      - ch9.eval.checkpoint_every
      - ch9.cases.${ch10.table_10_1.source}
      - ch9.cases.${ch10.table_10_1.target}
      - ch10.learning_starts_after_transfer
      - ch10.experience_buffer_size
      - ch10.table_10_1
      - ch10.seeds                 # the population
    outs:
      - ${data_dir}/ch10/train/${ch10.table_10_1.target}_from_${ch10.table_10_1.source}_${item.mode}_s${item.seed}:
          cache: false
      - ${data_dir}/ch10/models/${ch10.table_10_1.target}_from_${ch10.table_10_1.source}_${item.mode}_s${item.seed}

  ch10_ex_novo:
    meta: {training: true, population: true}   # a case's seeds train as one population
    matrix:
      run: ${ch10.table_10_2}
      seed: ${ch10.table_10_2_seeds}
    cmd: python pipeline/ch10_ex_novo.py --case ${item.run.case} --seed ${item.seed}
    deps:
      - pipeline/ch10_ex_novo.py
      - pipeline/_run_args.py
      - selfconf/chapters/ch10/population.py
      - selfconf/rl/population.py
      - selfconf/chapters/ch10/transfer.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/robots/__init__.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/chapters/ch10/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.episodes
      - ch9.resume_every
      - ch9.reward
      - ch9.scene
      - ch9.env
      - ch9.naf
      - ch9.eval.checkpoint_every
      - ch10.cases.${item.run.case}
      - ch10.table_10_2            # the case's entry (its source is checked)
      - ch10.table_10_2_seeds      # the population
    outs:
      - ${data_dir}/ch10/train/${item.run.case}_ex_novo_s${item.seed}:
          cache: false
      - ${data_dir}/ch10/models/${item.run.case}_ex_novo_s${item.seed}

  ch10_scalability:
    meta: {training: true}
    matrix:
      run: ${ch10.table_10_2}
      mode: ${ch10.table_10_2_modes}
      seed: ${ch10.table_10_2_seeds}
    cmd: python pipeline/ch10_scalability.py --case ${item.run.case} --mode ${item.mode} --seed ${item.seed}
    deps:
      - pipeline/ch10_scalability.py
      - ${data_dir}/ch9/train/${item.run.source}_s${item.seed}
      - ${data_dir}/ch9/models/${item.run.source}_s${item.seed}
      - selfconf/chapters/ch10/transfer.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/robots/__init__.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/chapters/ch10/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.episodes
      - ch9.resume_every
      - ch9.reward
      - ch9.scene
      - ch9.env
      - ch9.naf
      - ch9.eval.checkpoint_every
      - ch10.cases.${item.run.case}
      - ch9.cases.${item.run.source}
      - ch10.learning_starts_after_transfer
      - ch10.experience_buffer_size
    outs:
      - ${data_dir}/ch10/train/${item.run.case}_from_${item.run.source}_${item.mode}_s${item.seed}:
          cache: false
      - ${data_dir}/ch10/models/${item.run.case}_from_${item.run.source}_${item.mode}_s${item.seed}

  ch10_summary:
    cmd: python pipeline/ch10_summary.py
    deps:
      - pipeline/ch10_summary.py
      - ${data_dir}/ch10/train
      - ${data_dir}/ch9/train
      - selfconf/chapters/ch10/summary.py
      - selfconf/chapters/ch10/figures.py
      - selfconf/report/stats.py
      - selfconf/report/plotting.py
      - selfconf/config.py
      - selfconf/io.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/report/__init__.py
      - selfconf/rl/__init__.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - selfconf/chapters/ch10/transfer.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/chapters/ch10/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.seeds
      - ch10
    metrics:
      - ${metrics_dir}/ch10.json:
          cache: false
    outs:
      - ${figures_dir}/fig_10_2.png:
          cache: false
      - ${figures_dir}/fig_10_3.png:
          cache: false
      - ${figures_dir}/fig_10_4.png:
          cache: false
      - ${figures_dir}/fig_10_5.png:
          cache: false
      - ${figures_dir}/fig_10_6.png:
          cache: false
      - ${figures_dir}/fig_10_7.png:
          cache: false

  ch11_train:
    meta: {training: true}
    cmd: python pipeline/ch11_train.py --seed ${ch11.policy_seed}
    deps:
      - pipeline/ch11_train.py
      - selfconf/chapters/ch11/scenarios.py
      - selfconf/envs/multi_obstacle.py
      - selfconf/envs/weld.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/planning/__init__.py
      - selfconf/rl/__init__.py
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/robots/__init__.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch11/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.episodes
      - ch9.resume_every
      - ch9.reward
      - ch9.scene
      - ch9.env
      - ch9.naf
      - ch10.cases.case6
      - ch11.obstacle2
      - ch11.scenarios
      - ch11.policy_seed
    outs:
      - ${data_dir}/ch11/train/case_c_s${ch11.policy_seed}:
          cache: false
      - ${data_dir}/ch11/models/case_c_s${ch11.policy_seed}

  ch11_eval:
    matrix:
      scenario: [A, B, C]
      strategy: [e2e, hybrid]
      shard: ${ch11.protocol.shards}
    cmd: python pipeline/ch11_eval.py --scenario ${item.scenario} --strategy ${item.strategy} --shard ${item.shard}
    deps:
      - pipeline/ch11_eval.py
      - selfconf/chapters/ch11/protocol.py
      - selfconf/planning/hybrid.py
      - selfconf/planning/sbl.py
      - selfconf/planning/kinematics.py
      - selfconf/chapters/ch11/scenarios.py
      - selfconf/envs/multi_obstacle.py
      - selfconf/envs/weld.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - ${data_dir}/ch10/train/case6_from_case2_experience_s${ch11.policy_seed}/weights.npz
      - ${data_dir}/ch10/train/case7_from_case2_experience_s${ch11.policy_seed}/weights.npz
      - ${data_dir}/ch11/train/case_c_s${ch11.policy_seed}/weights.npz
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/planning/__init__.py
      - selfconf/rl/__init__.py
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/rl/noise.py
      - selfconf/robots/__init__.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch11/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.scene
      - ch9.env
      - ch9.reward
      - ch9.naf
      - ch10.cases
      - ch11.epsilon
      - ch11.hold_steps
      - ch11.policy_seed
      - ch11.scenarios
      - ch11.obstacle2
      - ch11.planner
      - ch11.protocol
    outs:
      - ${data_dir}/ch11/eval/${item.scenario}_${item.strategy}/shard${item.shard}.npz:
          cache: false

  ch11_start_probe:
    matrix:
      scenario: [A, B, C]
    cmd: python pipeline/ch11_start_probe.py --scenario ${item.scenario}
    deps:
      - pipeline/ch11_start_probe.py
      - ${data_dir}/ch10/train/case6_from_case2_experience_s${ch11.policy_seed}/weights.npz
      - ${data_dir}/ch10/train/case7_from_case2_experience_s${ch11.policy_seed}/weights.npz
      - ${data_dir}/ch11/train/case_c_s${ch11.policy_seed}/weights.npz
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/multi_obstacle.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/weld.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/planning/__init__.py
      - selfconf/planning/hybrid.py
      - selfconf/planning/kinematics.py
      - selfconf/chapters/ch11/protocol.py
      - selfconf/planning/sbl.py
      - selfconf/chapters/ch11/scenarios.py
      - selfconf/rl/__init__.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/rl/runs.py
      - selfconf/rl/training.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch11/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.scene
      - ch9.env
      - ch9.reward
      - ch9.naf
      - ch10.cases
      - ch11.policy_seed
      - ch11.scenarios
      - ch11.obstacle2
      - ch11.protocol
      - ch11.start_probe
    outs:
      - ${data_dir}/ch11/start_probe/${item.scenario}.npz:
          cache: false

  ch11_cases:
    cmd: python pipeline/ch11_cases.py
    deps:
      - pipeline/ch11_cases.py
      - selfconf/planning
      - selfconf/envs/multi_obstacle.py
      - selfconf/envs/weld.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - ${data_dir}/ch11/train/case_c_s${ch11.policy_seed}/weights.npz
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/rl/noise.py
      - selfconf/robots/__init__.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch11/__init__.py
      - selfconf/chapters/ch11/cases.py
      - selfconf/chapters/ch11/protocol.py
      - selfconf/chapters/ch11/scenarios.py
      - selfconf/rl/streams.py
    params:
      - ch9.scene
      - ch9.env
      - ch9.reward
      - ch9.naf
      - ch10.cases
      - ch11
    outs:
      - ${data_dir}/ch11/cases:
          cache: false

  ch11_summary:
    cmd: python pipeline/ch11_summary.py
    deps:
      - pipeline/ch11_summary.py
      - selfconf/chapters/ch11/summary.py
      - selfconf/chapters/ch11/figures.py
      - selfconf/report/plotting.py
      - selfconf/report/stats.py
      - benchmarks/results/ch11_time.json
      - ${data_dir}/ch11/eval
      - ${data_dir}/ch11/cases
      - ${data_dir}/ch11/start_probe
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/multi_obstacle.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/weld.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/planning/__init__.py
      - selfconf/planning/hybrid.py
      - selfconf/planning/kinematics.py
      - selfconf/chapters/ch11/protocol.py
      - selfconf/planning/sbl.py
      - selfconf/chapters/ch11/scenarios.py
      - selfconf/report/__init__.py
      - selfconf/rl/__init__.py
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch11/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.scene
      - ch9.env.control_dt
      - ch11
      - figures_dir
      - metrics_dir
    metrics:
      - ${metrics_dir}/ch11.json:
          cache: false
    outs:
      - ${figures_dir}/fig_11_1.png:
          cache: false
      - ${figures_dir}/fig_11_2.png:
          cache: false
      - ${figures_dir}/fig_11_3.png:
          cache: false
      - ${figures_dir}/fig_11_4.png:
          cache: false
      - ${figures_dir}/fig_11_5.png:
          cache: false
      - ${figures_dir}/fig_11_7.png:
          cache: false
      - ${figures_dir}/fig_11_8.png:
          cache: false

  ch12_operator:
    cmd: python pipeline/ch12_operator.py
    deps:
      - pipeline/ch12_operator.py
      - pipeline/_ch12.py
      - selfconf/chapters/ch12/operator.py
      - selfconf/chapters/ch12/bags.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/teleoperation.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/robots/ur5.py
      - selfconf/chapters/ch12/specs.py
      - selfconf/rl/runs.py
      - selfconf/bagio.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch12/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch12.operator
      - ch12.scene
    outs:
      - ${data_dir}/ch12/operator/train
      - ${data_dir}/ch12/operator/test
      - ${data_dir}/ch12/operator/experiments
      - ${data_dir}/ch12/operator/fast
      - ${data_dir}/ch12/operator/summary.json:
          cache: false

  ch12_train:
    meta: {training: true, population: true}   # the seeds train as one population
    matrix:
      seed: ${ch12.seeds}
    cmd: python pipeline/ch12_train.py --seed ${item.seed}
    deps:
      - pipeline/ch12_train.py
      - pipeline/_ch12.py
      - ${data_dir}/ch12/operator/train
      - selfconf/chapters/ch12/specs.py
      - selfconf/chapters/ch12/operator.py
      - selfconf/chapters/ch12/bags.py
      - selfconf/envs/teleoperation.py
      - selfconf/robots/ur5.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/robots/__init__.py
      - selfconf/rl/runs.py
      - selfconf/bagio.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch12/__init__.py
      - selfconf/chapters/ch12/population.py
      - selfconf/rl/population.py
      - selfconf/rl/streams.py
    params:
      - ch12.episodes
      - ch12.resume_every
      - ch12.reward
      - ch12.env
      - ch12.naf
      - ch12.scene
      - ch12.operator.idle_s
      - ch12.seeds               # the population
    outs:
      - ${data_dir}/ch12/train/drl_s${item.seed}:
          cache: false
      - ${data_dir}/ch12/models/drl_s${item.seed}

  ch12_test:
    matrix:
      seed: ${ch12.seeds}
    cmd: python pipeline/ch12_test.py --seed ${item.seed}
    deps:
      - pipeline/ch12_test.py
      - pipeline/_ch12.py
      - ${data_dir}/ch12/train/drl_s${item.seed}
      - ${data_dir}/ch12/operator/test
      - selfconf/chapters/ch12/specs.py
      - selfconf/chapters/ch12/bags.py
      - selfconf/envs/teleoperation.py
      - selfconf/robots/ur5.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/chapters/ch12/operator.py
      - selfconf/rl/runs.py
      - selfconf/bagio.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch12/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch12.reward
      - ch12.env
      - ch12.naf
      - ch12.scene
      - ch12.eval
    outs:
      - ${data_dir}/ch12/eval/drl_s${item.seed}.json:
          cache: false

  ch12_experiments:
    cmd: python pipeline/ch12_experiments.py
    deps:
      - pipeline/ch12_experiments.py
      - pipeline/_ch12.py
      - ${data_dir}/ch12/train/drl_s${ch12.eval.experiment_seed}
      - ${data_dir}/ch12/operator/experiments
      - ${data_dir}/ch12/operator/fast
      - selfconf/chapters/ch12/experiments.py
      - selfconf/chapters/ch12/specs.py
      - selfconf/chapters/ch12/bags.py
      - selfconf/mpc/teleop_mpc.py
      - selfconf/envs/teleoperation.py
      - selfconf/robots/ur5.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/mpc/__init__.py
      - selfconf/rl/__init__.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/chapters/ch12/operator.py
      - selfconf/rl/runs.py
      - selfconf/bagio.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch12/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch12.reward
      - ch12.env
      - ch12.naf
      - ch12.scene
      - ch12.mpc
      - ch12.eval
      - ch12.operator
    outs:
      - ${data_dir}/ch12/experiments

  ch12_summary:
    cmd: python pipeline/ch12_summary.py
    deps:
      - pipeline/ch12_summary.py
      - pipeline/_ch12.py
      - ${data_dir}/ch12/train
      - ${data_dir}/ch12/eval
      - ${data_dir}/ch12/experiments
      - selfconf/chapters/ch12/summary.py
      - selfconf/chapters/ch12/figures.py
      - selfconf/chapters/ch10/figures.py
      - selfconf/report/stats.py
      - selfconf/report/plotting.py
      - selfconf/io.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/teleoperation.py
      - selfconf/errors.py
      - selfconf/mpc/__init__.py
      - selfconf/mpc/teleop_mpc.py
      - selfconf/report/__init__.py
      - selfconf/rl/__init__.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/robots/ur5.py
      - selfconf/chapters/ch12/bags.py
      - selfconf/chapters/ch12/experiments.py
      - selfconf/chapters/ch12/operator.py
      - selfconf/chapters/ch12/specs.py
      - selfconf/rl/runs.py
      - selfconf/bagio.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch12/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch12.seeds
      - ch12.eval
      - ch12.env.control_dt
    metrics:
      - ${metrics_dir}/ch12.json:
          cache: false
    outs:
      - ${figures_dir}/fig_12_3.png:
          cache: false
      - ${figures_dir}/fig_12_4.png:
          cache: false
      - ${figures_dir}/fig_12_5.png:
          cache: false
      - ${figures_dir}/fig_12_6.png:
          cache: false
      - ${figures_dir}/fig_12_7.png:
          cache: false

  ch13_train:
    meta: {training: true}
    cmd: python pipeline/ch13_train.py
    deps:
      - pipeline/ch13_train.py
      - selfconf/chapters/ch13/specs.py
      - selfconf/envs/vt6.py
      - selfconf/envs/weld.py
      - selfconf/robots/epson_vt6.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/noise.py
      - selfconf/rl/training.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/robots/comau_smart3.py
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/robots/__init__.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch13/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.reward
      - ch9.env
      - ch9.scene
      - ch10.cases
      - ch13.episodes
      - ch13.seed
      - ch13.resume_every
      - ch13.case
      - ch13.naf
      - ch13.scene
      - ch13.area
    outs:
      - ${data_dir}/ch13/train/vt6_s${ch13.seed}:
          cache: false
      - ${data_dir}/ch13/models/vt6_s${ch13.seed}

  ch13_replay:
    cmd: python pipeline/ch13_replay.py
    deps:
      - pipeline/ch13_replay.py
      - selfconf/replay
      - selfconf/chapters/ch13/specs.py
      - selfconf/envs/vt6.py
      - selfconf/envs/weld.py
      - selfconf/robots/epson_vt6.py
      - selfconf/planning/hybrid.py
      - selfconf/planning/sbl.py
      - selfconf/planning/kinematics.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/reward.py
      - selfconf/envs/gym_adapter.py
      - selfconf/rl/naf.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - ${data_dir}/ch13/train/vt6_s${ch13.seed}/weights.npz
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/planning/__init__.py
      - selfconf/rl/__init__.py
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/rl/noise.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/chapters/ch12/bags.py
      - selfconf/rl/runs.py
      - selfconf/bagio.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch13/__init__.py
      - selfconf/chapters/ch13/bridge.py
      - selfconf/rl/streams.py
    params:
      - ch9.env
      - ch9.reward
      - ch9.scene
      - ch10.cases
      - ch11.planner
      - ch11.hold_steps
      - ch13
    outs:
      - ${data_dir}/ch13/replay

  ch13_summary:
    cmd: python pipeline/ch13_summary.py
    deps:
      - pipeline/ch13_summary.py
      - selfconf/chapters/ch13/summary.py
      - selfconf/chapters/ch13/figures.py
      - selfconf/report/plotting.py
      - selfconf/replay/bags.py
      - selfconf/chapters/ch13/analysis.py
      - selfconf/robots/epson_vt6.py
      - ${data_dir}/ch13/train/vt6_s${ch13.seed}/episodes.json
      - ${data_dir}/ch13/replay
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/config.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/envs/vt6.py
      - selfconf/envs/weld.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/planning/__init__.py
      - selfconf/planning/hybrid.py
      - selfconf/planning/kinematics.py
      - selfconf/planning/sbl.py
      - selfconf/replay/__init__.py
      - selfconf/chapters/ch13/bridge.py
      - selfconf/replay/client.py
      - selfconf/replay/motion.py
      - selfconf/replay/spel.py
      - selfconf/report/__init__.py
      - selfconf/chapters/ch10/figures.py
      - selfconf/chapters/ch12/figures.py
      - selfconf/rl/__init__.py
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - selfconf/chapters/ch13/specs.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/robots/ur5.py
      - selfconf/chapters/ch12/bags.py
      - selfconf/rl/runs.py
      - selfconf/bagio.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch13/__init__.py
      - selfconf/rl/streams.py
    params:
      - ch9.env
      - ch9.scene
      - ch13
      - figures_dir
      - metrics_dir
    metrics:
      - ${metrics_dir}/ch13.json:
          cache: false
    outs:
      - ${figures_dir}/fig_13_7.png:
          cache: false
      - ${figures_dir}/fig_13_8.png:
          cache: false
      - ${figures_dir}/fig_13_9.png:
          cache: false

  report:
    cmd: python pipeline/report.py
    deps:
      - pipeline/report.py
      - selfconf/report
      - selfconf/config.py
      - ${report.reference}
      - ${report.claims}
      - ${report.deviations}
      - ${metrics_dir}/ch2_trajectories.json
      - ${metrics_dir}/ch5_smc.json
      - ${metrics_dir}/ch5_vga.json
      - ${metrics_dir}/ch5_comau.json
      - ${metrics_dir}/ch5_profiles.json
      - ${metrics_dir}/ch5_adrc.json
      - ${metrics_dir}/ch5_sensitivity.json
      - ${metrics_dir}/ch6.json
      - ${metrics_dir}/ch9.json
      - ${metrics_dir}/ch9_ablation.json
      - ${metrics_dir}/ch10.json
      - ${metrics_dir}/ch11.json
      - ${metrics_dir}/ch12.json
      - ${metrics_dir}/ch13.json
      - benchmarks/results/naf_peers.json
      - benchmarks/results/transfer_time.json
      - benchmarks/results/mpc_time.json
      - benchmarks/results/ch11_time.json
      - selfconf/__init__.py
      - selfconf/artifacts.py
      - selfconf/envs/__init__.py
      - selfconf/envs/actions.py
      - selfconf/envs/collision_avoidance.py
      - selfconf/envs/gym_adapter.py
      - selfconf/envs/reward.py
      - selfconf/envs/seeding.py
      - selfconf/errors.py
      - selfconf/io.py
      - selfconf/rl/__init__.py
      - selfconf/chapters/ch09/ablation.py
      - selfconf/chapters/ch09/evaluation.py
      - selfconf/rl/naf.py
      - selfconf/rl/noise.py
      - selfconf/rl/policies.py
      - selfconf/rl/training.py
      - selfconf/robots/__init__.py
      - selfconf/robots/comau_smart3.py
      - selfconf/chapters/ch09/specs.py
      - selfconf/rl/runs.py
      - selfconf/chapters/__init__.py
      - selfconf/chapters/ch02/__init__.py
      - selfconf/chapters/ch02/verdicts.py
      - selfconf/chapters/ch05/__init__.py
      - selfconf/chapters/ch05/verdicts.py
      - selfconf/chapters/ch06/__init__.py
      - selfconf/chapters/ch06/verdicts.py
      - selfconf/chapters/ch09/__init__.py
      - selfconf/chapters/ch09/ablation_report.py
      - selfconf/chapters/ch09/verdicts.py
      - selfconf/chapters/ch10/__init__.py
      - selfconf/chapters/ch10/verdicts.py
      - selfconf/chapters/ch11/__init__.py
      - selfconf/chapters/ch11/verdicts.py
      - selfconf/chapters/ch12/__init__.py
      - selfconf/chapters/ch12/verdicts.py
      - selfconf/chapters/ch13/__init__.py
      - selfconf/chapters/ch13/verdicts.py
      - selfconf/thesis_tables.py
      - selfconf/rl/streams.py
    params:
      - report
      - metrics_dir
    outs:
      - ${report.output}:
          cache: false

# `dvc plots show` / `dvc plots diff`: the learning curves of the chapters whose training logs are shipped
# (git-tracked); Chapters 6, 10 and 12 join when they are re-run with their logs tracked. The ablation's
# logs are not plotted: their rows gain diagnostics after the warm-up, which DVC's renderer refuses.
plots:
  - Figure 9.3 (seed 0) training reward:
      template: linear
      x: episode
      y_label: episode reward
      x_label: episode
      y:
          data/ch9/train/case1_s0/episodes.json: reward
          data/ch9/train/case2_s0/episodes.json: reward
          data/ch9/train/case3_s0/episodes.json: reward
          data/ch9/train/case4_s0/episodes.json: reward
          data/ch9/train/case2_random_init_s0/episodes.json: reward
          data/ch9/train/case4_random_init_s0/episodes.json: reward
  - Chapter 9 training collisions per episode (seed 0):
      template: linear
      x: episode
      y_label: collision steps
      x_label: episode
      y:
          data/ch9/train/case1_s0/episodes.json: collisions
          data/ch9/train/case2_s0/episodes.json: collisions
          data/ch9/train/case3_s0/episodes.json: collisions
          data/ch9/train/case4_s0/episodes.json: collisions
          data/ch9/train/case2_random_init_s0/episodes.json: collisions
          data/ch9/train/case4_random_init_s0/episodes.json: collisions
  - Figure 9.4 (seed 0) TD loss:
      template: linear
      x: episode
      y_label: mean TD loss
      x_label: episode
      y:
          data/ch9/train/case1_s0/episodes.json: loss
          data/ch9/train/case2_s0/episodes.json: loss
          data/ch9/train/case3_s0/episodes.json: loss
          data/ch9/train/case4_s0/episodes.json: loss
          data/ch9/train/case2_random_init_s0/episodes.json: loss
          data/ch9/train/case4_random_init_s0/episodes.json: loss
  - Chapter 11 Case C and Chapter 13 VT6 training reward:
      template: linear
      x: episode
      y_label: episode reward
      x_label: episode
      y:
          data/ch11/train/case_c_s0/episodes.json: reward
          data/ch13/train/vt6_s0/episodes.json: reward
