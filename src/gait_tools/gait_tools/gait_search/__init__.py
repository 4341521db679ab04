"""gait_search: search CPG, feedback and controller parameters that walk (thesis section 6.2).

    gait_search [--trials N] [--timeout S] [--jobs N] [--seed S]
                [--storage URL] [--study NAME] [--model matsuoka|van_der_pol] [--base PRESET]
                [--scenarios NAME,NAME,...] [--duration S] [--sampler tpe|random|cmaes]
                [--warm-start OTHER_STUDY] [--out PRESET.yaml]

The thesis finds its parameters by hand and says there is no systematic way (section 6.2).
This tool is one: an optuna study over the in-process closed loop (gait_tools.harness, the
same cores as the three nodes), scored by gait_eval metrics over several terrains, seeds and
pushes, so a parameter set has to be robust, not tuned to one track.

Models. --model matsuoka (the default) searches the Matsuoka CPG of eq. 5.1-5.3 and the
controller's gains; --model van_der_pol searches appendix A's four coupled Van der Pol
oscillators with eq. 5.8-5.9 feedback and keeps the --base preset's controller. Each model has
its own space and version (`space.SPACES`; `--list --model M` prints it).

Storage and parallelism. Trials live in an optuna RDB storage (default SQLite under
runs/search/); the same --storage/--study resumes a study, and several machines can work on
one study through any RDB URL optuna accepts. --jobs worker processes (default: every core)
each run optuna's optimize loop on the shared storage: processes, because the rollouts are
pure-Python loops and threads would serialise on the GIL.

Reproducibility. Rollouts are deterministic, so every trial's score can be recomputed from
its parameters. The sampler of worker k is seeded with seed * 1000 + k; with --jobs 1 a
whole study is reproducible from --seed. With several workers the order in which trials
finish (and so what each sampler has seen) depends on timing.

Output. --out writes the best trial as a preset (ROS 2 params file) that cpg_node,
posture_controller_node, biped_sim_node and gait_eval load: the --base preset with the
searched keys overridden, and comments saying how it was found.

Modules, one job each: `space` (the searched numbers and how a point becomes node parameters),
`scenarios` (the rollouts), `scoring` (rollout_score, trial_score, evaluate_preset), `study`
(optuna: objective, storage, samplers, workers), `preset_file` (the preset written with --out)
and `cli` (the command line).
"""
from gait_tools.gait_search.cli import main

__all__ = ['main']
