# R2P-VAE with a sigma per parameter (heteroscedastic decoder), otherwise as r2p_noisy: noisy
# radiographs at 12 us, high and low velocities (r2pvae README).
# r2pvae fit --config r2p_noisy_sigma_per_param --data.paths DIR_OF_SHARDS
seed_everything: 0
trainer:
  accelerator: auto          # GPU(s) when present, else CPU
  devices: auto              # every visible GPU; several => DDP (strategy auto)
  strategy: auto
  max_epochs: 2000
  log_every_n_steps: 10
  logger:
    class_path: pytorch_lightning.loggers.CSVLogger
    init_args:
      save_dir: runs
      name: r2p_noisy_sigma_per_param
  callbacks:
    - class_path: pytorch_lightning.callbacks.ModelCheckpoint
      init_args:
        monitor: val_loss
        mode: min
        save_top_k: 1
        save_last: true
        filename: "best-{epoch}-{val_loss:.4f}"
    - class_path: pytorch_lightning.callbacks.EarlyStopping
      init_args:
        monitor: val_loss
        mode: min
        patience: 100
model:
  class_path: r2pvae.modules.SigmaPerParamVAEModule
  init_args:
    latent_dim: 64
    lr: 1.0e-4
    weight_decay: 1.0e-2
    n_blocks: auto             # depth rule: r2pvae.models.blocks.auto_depth (5 at 64 x 488)
    base_channels: 8
    channel_step: 8
    hidden: 256
    encoder_hidden: 256
    log_sigma_min: -4.0
data:
  paths: [data/shards]       # a directory of *.h5 shards (or a list of files); override with --data.paths
  observable: noisy
  velocities: [high, low]
  times: null
  target: parameters
  batch_size: 64
  num_workers: 4
