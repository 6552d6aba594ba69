# R2D-Net sized for a CPU: the paper's U-Net (r2d_net.yaml) with 16 channels at the first
# level and 16 more per level instead of 64 and 64 (about 16x fewer operations); the study
# scales train it. Noisy radiographs (high, low) -> aluminium densities.
# r2pvae fit --config r2d_net_cpu --data.paths DIR_OF_SHARDS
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
      name: r2d_net_cpu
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
        patience: 50
model:
  class_path: r2pvae.modules.R2DModule
  init_args:
    levels: auto               # depth rule: r2pvae.models.blocks.auto_depth (5 at 64 x 488)
    base_channels: 16
    channel_step: 16
    lr: 1.0e-4
    weight_decay: 1.0e-2
data:
  paths: [data/shards]       # a directory of *.h5 shards (or a list of files); override with --data.paths
  observable: noisy
  velocities: [high, low]
  times: null
  target: density
  batch_size: 32
  num_workers: 4
