# The study scale: the paper's findings reproduced in pattern on one 2-core machine in about
# 90 minutes (generate, train, evaluate), resumable stage by stage. Chosen from measured costs
# (BENCHMARKS.md), and measured again on the committed run (docs/study/README.md):
#   generation  1.18 CPU s per sample at 16 × 122 (three speeds, 12 µs each; the 0.75 this
#               scale was first sized by is an earlier solver's)
#               -> 5,000 samples ≈ 50 min on two workers (57.5 min with other work beside);
#   training    D2P ~1,100 samples/s at 16 × 122 (in memory, two threads), R2P ~680
#               -> 4,000 training samples × 60 epochs: six D2P ≈ 24 min, two R2P ≈ 12 min;
#   evaluation  ~17 ms per test case (1,000 posterior samples): 1.3 min for the eight.
# The reconstruct and mismatch stages add about 35 min; the three estimators 82 min with the
# noise bank (σ-VAE 36, per-parameter σ-VAE 27, flow 19 min for 20 epochs, load 2-3).
# 32 × 244 (1.2–1.4 s per run, four times the training cost per sample) does not fit.
name: study
label: the paper's study in pattern (16 × 122 grid, 5,000 vectors, 60 epochs)
dataset:
  config: demo
  set:
    name: study
    n_samples: 5000
    shard_size: 250
    split: {train: 0.8, validation: 0.1, test: 0.1}       # 500 test cases
    scene.nr: 16
    scene.nz: 122
    scene.times: series
  workers: null
train:
  experiments: [d2p_low, d2p_medium, d2p_high, d2p_high_time_series, d2p_high_medium,
                d2p_high_low, r2p_clean, r2p_noisy]
  set:                         # beside the shipped (paper) configs, what a 90-minute run needs
    trainer.max_epochs: 60
    model.init_args.lr: 1.0e-3
    model.init_args.lr_schedule: cosine
    data.num_workers: 0        # the split is held in memory; loader processes only cost
    data.batch_size: 64
estimators:                    # every estimator on noisy high + low, against the information limit
  experiments: [r2p_noisy, r2p_noisy_sigma_per_param, r2p_noisy_flow]
  seeds: [0]                   # add seeds for an ensemble: only the new runs are trained
  # The study's r2p_noisy learned the stored noise by heart (training MSE 0.98 -> 0.28 while the
  # validation MSE rose from 0.91 at epoch 17 to 1.34 at 60; its logs), so more epochs alone
  # would not help: every estimator trains on 4 fresh draws of the in-population noise per
  # training sample beside the stored one (pipeline/noise_bank.py), 20 epochs of 5 x 4,000
  # rows = 100 passes over each parameter vector (60 before), cosine decay from 1e-3 (train.set).
  noise_draws: 4
  set:
    trainer.max_epochs: 20
  bound: docs/study/estimator_bound.json   # python workflows/estimator_bound.py --lhs 4
evaluate:
  n_posterior: 1000
  seed: 0
reconstruct:                   # 50 cases × (20 draws + the mean) × 2 noise kinds = 2,100 runs,
  experiment: r2p_noisy        # 0.7 CPU s each at 16 × 122 (both speeds, measured):
  n_cases: 50                  # ≈ 25 CPU min, 13 min on two cores
  n_samples: 20
  seed: 0
  r2d_net: r2d_net_cpu  # the CPU-sized U-Net (16 channels): ~3 min per epoch here
  r2d_set: {trainer.max_epochs: 10}
mismatch:                      # Tillotson aluminium (pipeline/mismatch.py), a model never
  porosity: [fig_density_rad_vis, fig_initial, fig_line_outs, fig_ood_noise, fig_r2d_recon]
  noise_draws: 10              # noisy radiograph pairs per case (50 ROC positives)
  n_posterior: 1000            # raw posterior draws per pair (the box-edge table)
  n_samples: 20                # in-box draws of the first pair run back through hydro:
  seed: 0                      # 5 × 21 runs at 16 × 122, ~1.5 CPU min; table ~45 s
  table_nodes: 48
  box_experiments: [r2p_clean] # its posterior on the clean radiographs of the same runs too
report:
  simulator_error: >-
    16 × 122 is the coarsest row of the accuracy-against-cost table: L1 0.021 g/cm³ (high
    speed) and 0.014 (low) from the 128 × 976 reference at 12 µs (BENCHMARKS.md "Hydro:
    flyer-plate accuracy against cost")
  continuity: >-
    simulator continuity floor at this grid: a 1e-9 relative change of any of the
    nine aluminium parameters, at the box's centre and its all-minimum and all-maximum
    corners, moves the aluminium density by at most 8.3e-9 g/cm³ RMS (1.4e-7 in a cell) at
    4, 8 and 12 µs, at every speed; the response is linear (1e-6 / 1e-9 ratio 100-10,000) in
    81 of 81 cases at 4 and 8 µs and 80 of 81 at 12 µs (medium speed, all-minimum corner, s:
    ratio 89 at an RMS of 5.9e-12, the round-off floor) (BENCHMARKS.md "Continuity, the
    whole sweep at 16 × 122")
  domain: >-
    the paper's domain (r ≤ 1.6 cm) with the case faces as free sides (vacuum beyond);
    widening it with void to r = 2.4 cm moves the aluminium density at 12 µs by 0.20 g/cm³
    RMS in the high-speed ROI and 0.006 in the low-speed one (64 × 488;
    packages/hydro/docs/flyer_plate.md "The domain's edge")
  scale_note: every stage resumable; wall times and load beside each stage below
  field_signal: docs/study/field_signal_16x122.json   # workflows/field_signal.py --nr 16 ...
  bound_note: >-
    the bound's sensitivities come from this study's solver at 16 × 122, which meets the
    continuity bound there (81 / 81 / 80 of 81 cases at 4 / 8 / 12 µs); at the high speed the
    central differences of rho0, rho_p, cs, gamma0 and ce still move by 16-96 % between steps
    of 1e-2 to 1e-5 box widths (a piecewise-smooth map whose kinks lie closer than 1e-4 box
    widths), so their CRBs hold to a factor ~2-3, those of s, ps, pe and n (converged) to a
    few per cent (docs/information_limit_rerun.md); the CRB also moves by several times from
    one point of the box to another (the range column)
  differences:
    - "grid 16 × 122 (0.1 cm cells) instead of 64 × 488: fronts span fewer cells, so the
      parameters that move them by little (cs, s, n) are harder to see than in the paper"
    - "5,000 vectors (4,000 for training) and 60 epochs with a cosine learning-rate decay
      instead of 10,000 and up to 2,000 epochs with early stopping"
    - "the encoder is three blocks deep on 16 × 122 density (four on radiographs), by the
      depth rule of r2pvae.models.blocks.auto_depth"
    - "our own open hydrocode, not CTH"
    - "R2D-Net with 16 channels at its first level and 16 more per level (r2d_net_cpu) and
      10 epochs, instead of the paper's 64 and 64 trained to early stopping on a GPU"
