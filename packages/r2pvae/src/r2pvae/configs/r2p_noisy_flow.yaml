# Conditional normalising flow (zuko NSF) on the R2P-VAE's data and encoder: noisy radiographs
# at 12 us, high and low velocities; widths and correlations per parameter (r2pvae README).
# r2pvae fit --config r2p_noisy_flow --data.paths DIR_OF_SHARDS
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
      name: r2p_noisy_flow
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
  class_path: r2pvae.modules.FlowModule
  init_args:
    lr: 1.0e-4
    weight_decay: 1.0e-2
    n_blocks: auto             # the sigma-VAE's encoder and depth rule (5 blocks at 64 x 488)
    base_channels: 8
    channel_step: 8
    hidden: 256                # image features h = the flow's context
    flow: nsf                  # rational-quadratic spline transforms (maf: affine)
    transforms: 3
    flow_hidden: [128, 128]
    bins: 8
data:
  paths: [data/shards]       # a directory of *.h5 shards (or a list of files); override with --data.paths
  observable: noisy
  velocities: [high, low]
  times: null
  target: parameters
  batch_size: 64
  num_workers: 4
