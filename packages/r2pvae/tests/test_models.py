"""Network shapes (the paper's sizes), derived flatten size, U-Net padding and column fold."""

from __future__ import annotations

import pytest
import torch

from r2pvae.models import ConditionalVAE, R2DNet, fold_columns
from r2pvae.models.unet import pad_amounts


@pytest.mark.parametrize(("shape", "flat"), [((2, 488, 128), 40 * 15 * 4),
                                             ((1, 488, 64), 40 * 15 * 2),
                                             ((7, 488, 64), 40 * 15 * 2),
                                             ((1, 32, 32), 40)])
def test_flatten_size_from_input_shape(shape, flat):
    net = ConditionalVAE(shape)
    assert net.flat_size == flat
    assert net.image_mlp[0].in_features == flat
    assert net.encoder[0].in_features == 265 and net.encoder[-1].out_features == 128
    assert net.decoder[0].in_features == 320 and net.decoder[-1].out_features == 9


def test_r2p_vae_runs_two_radiograph_channels():
    net = ConditionalVAE((2, 488, 128))
    x, theta = torch.randn(2, 2, 488, 128), torch.randn(2, 9)
    theta_hat, mu, log_sigma = net(x, theta)
    assert theta_hat.shape == (2, 9) and mu.shape == (2, 64) and log_sigma.shape == (2, 64)
    assert torch.all(log_sigma > -4.0)  # softclipped
    assert net.sample(x, 5).shape == (2, 5, 9)
    with pytest.raises(ValueError, match="too small"):
        ConditionalVAE((1, 16, 64))


def test_split_decoder_equals_plain_decode():
    net = ConditionalVAE((1, 32, 32)).double()
    x = torch.randn(3, 1, 32, 32, dtype=torch.float64)
    z = torch.randn(3, 4, 64, dtype=torch.float64)
    fast = net.sample(x, 4, z=z)
    h = net.features(x)[:, None, :].expand(-1, 4, -1)
    torch.testing.assert_close(fast, net.decode(h, z), rtol=1e-12, atol=1e-12)


@torch.no_grad()
def test_r2d_net_maps_radiograph_pair_to_two_density_fields():
    net = R2DNet()  # paper sizes: 64 channels, +64 per level, five levels
    assert [b.conv1.out_channels for b in net.down] == [128, 192, 256, 320, 384]
    y = net(torch.randn(2, 2, 488, 128))
    assert y.shape == (2, 2, 488, 64)


def test_padding_and_fold():
    assert pad_amounts(488) == (12, 12) and pad_amounts(128) == (0, 0)
    assert pad_amounts(33) == (15, 16)
    # column c of 2 nr sits at x_c = -R + (c + ½)Δ; |x| = r_j for c = nr + j and nr - 1 - j
    nr = 4
    x = torch.arange(2 * nr, dtype=torch.float64) - nr + 0.5  # x in units of Δ
    torch.testing.assert_close(fold_columns(x.abs()), torch.arange(nr, dtype=torch.float64) + 0.5)
    torch.testing.assert_close(fold_columns(x), torch.zeros(nr, dtype=torch.float64))  # odd part
    with pytest.raises(ValueError, match="even"):
        fold_columns(torch.zeros(5))


def test_small_r2d_net_pads_and_crops_any_height():
    net = R2DNet(2, 2, levels=2, base_channels=4, channel_step=4)
    for height in (20, 21, 23):
        y = net(torch.randn(1, 2, height, 16))
        assert y.shape == (1, 2, height, 8)
    y.sum().backward()
    assert net.inp.conv1.weight.grad is not None


@pytest.mark.parametrize(("shape", "depth"), [((1, 488, 64), 5), ((2, 488, 128), 5),
                                              ((2, 122, 16), 3), ((2, 122, 32), 4),
                                              ((2, 61, 8), 2), ((7, 61, 16), 3)])
def test_auto_depth_follows_the_input(shape, depth):
    """As many 2×2 poolings as leave both sides ≥ 2, at most the paper's five."""
    net = ConditionalVAE(shape, n_blocks="auto")
    assert net.n_blocks == depth and len(net.conv) == depth
    assert net.conv(torch.zeros(1, *shape)).shape[-1] >= 2


def test_auto_depth_at_the_papers_grid_is_the_papers_network():
    auto, paper = ConditionalVAE((1, 488, 64), n_blocks="auto"), ConditionalVAE((1, 488, 64))
    assert [p.shape for p in auto.parameters()] == [p.shape for p in paper.parameters()]
    assert auto.flat_size == 40 * 15 * 2


@pytest.mark.parametrize("shape", [(1, 61, 3), (2, 3, 40)])
def test_input_too_small_for_any_model_names_its_shape(shape):
    with pytest.raises(ValueError, match=rf"input_shape: {shape[1]} × {shape[2]} is too small"):
        ConditionalVAE(shape, n_blocks="auto")


def test_module_checkpoint_states_the_resolved_depth():
    from r2pvae.modules import R2DModule, VAEModule

    assert VAEModule((2, 61, 8), n_blocks="auto").hparams.n_blocks == 2
    assert R2DModule((2, 61, 16), levels="auto").hparams.levels == 3
