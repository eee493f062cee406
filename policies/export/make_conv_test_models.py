#!/usr/bin/env python3
"""Builds the small convolutional test models of rsim's ONNX executor and their PyTorch outputs.

Writes, under tests/testdata/nn/ (or --out):
  conv_cnn.onnx          a small image CNN: Conv2d, BatchNorm2d, ReLU, MaxPool2d, a dilated
                         grouped Conv2d, AdaptiveAvgPool2d(1) (exported as GlobalAveragePool),
                         Linear. The exporter folds a BatchNorm2d that follows a Conv2d into the
                         Conv's weights; the one after MaxPool2d stays a BatchNormalization
  conv_cnn_x.npy         its input, float32 [2, 3, 24, 32]
  conv_cnn_y.npy         PyTorch's output, float32 [2, 10]
  conv_unet.onnx         a 1-D conditional UNet block in the style of diffusion policy: Conv1d,
                         GroupNorm, Mish, a strided Conv1d down, ConvTranspose1d up, a sinusoidal
                         timestep embedding and FiLM conditioning through a Linear layer
  conv_unet_sample.npy   float32 [2, 16, 4]  (batch, horizon, action dim)
  conv_unet_timestep.npy int64 [2]
  conv_unet_cond.npy     float32 [2, 8]      (global conditioning)
  conv_unet_y.npy        PyTorch's output, float32 [2, 16, 4]

Both models are exported at opset 17 with the legacy TorchScript exporter (dynamo=False), which
writes GroupNorm as Reshape + InstanceNormalization + Reshape + Mul + Add and Mish as
Softplus * Tanh, with a dynamic batch axis named "batch". The C++ test
tests/nn/conv_models_test.cc runs them in rsim and compares with the saved outputs; CI has no
Python, so the generated files are committed. Deterministic: fixed seeds, CPU, float32.

Usage: /tmp/tv/bin/python policies/export/make_conv_test_models.py [--out DIR]
"""

import argparse
import math
import pathlib

import numpy as np
import torch
from torch import nn

OPSET = 17
REPO = pathlib.Path(__file__).resolve().parents[2]


class SmallCnn(nn.Module):
    def __init__(self):
        super().__init__()
        self.features = nn.Sequential(
            nn.Conv2d(3, 8, kernel_size=3, padding=1),
            nn.BatchNorm2d(8),
            nn.ReLU(),
            nn.MaxPool2d(2),
            nn.BatchNorm2d(8),  # not after a Conv, so the exporter keeps it as BatchNormalization
            nn.Conv2d(8, 16, kernel_size=3, stride=2, padding=1, bias=False),
            nn.BatchNorm2d(16),
            nn.ReLU(),
            nn.Conv2d(16, 16, kernel_size=3, padding=2, dilation=2, groups=4),
            nn.ReLU(),
            nn.AdaptiveAvgPool2d(1),
        )
        self.head = nn.Linear(16, 10)

    def forward(self, x):
        return self.head(torch.flatten(self.features(x), 1))


def timestep_embedding(t, dim):
    """Sin and cos of the timestep at `dim // 2` geometrically spaced frequencies."""
    half = dim // 2
    freqs = torch.exp(-math.log(10000.0) * torch.arange(half, dtype=torch.float32) / (half - 1))
    angles = t.to(torch.float32)[:, None] * freqs[None, :]
    return torch.cat([torch.sin(angles), torch.cos(angles)], dim=-1)


class ConvNormMish(nn.Sequential):
    def __init__(self, cin, cout, k, groups=4):
        super().__init__(nn.Conv1d(cin, cout, k, padding=k // 2), nn.GroupNorm(groups, cout),
                         nn.Mish())


class FilmBlock(nn.Module):
    """Two Conv-GroupNorm-Mish layers; the conditioning scales and shifts the first's output."""

    def __init__(self, cin, cout, cond_dim):
        super().__init__()
        self.first = ConvNormMish(cin, cout, 3)
        self.second = ConvNormMish(cout, cout, 3)
        self.film = nn.Sequential(nn.Mish(), nn.Linear(cond_dim, 2 * cout))
        self.skip = nn.Conv1d(cin, cout, 1) if cin != cout else nn.Identity()
        self.cout = cout

    def forward(self, x, cond):
        h = self.first(x)
        scale_shift = self.film(cond).reshape(-1, 2, self.cout, 1)
        h = h * scale_shift[:, 0] + scale_shift[:, 1]
        return self.second(h) + self.skip(x)


class SmallUnet1d(nn.Module):
    def __init__(self, action_dim=4, cond_dim=8, width=16, t_dim=8):
        super().__init__()
        self.t_dim = t_dim
        self.t_mlp = nn.Sequential(nn.Linear(t_dim, 16), nn.Mish(), nn.Linear(16, t_dim))
        c = t_dim + cond_dim
        self.down_block = FilmBlock(action_dim, width, c)
        self.down = nn.Conv1d(width, width, 3, stride=2, padding=1)
        self.mid = FilmBlock(width, width, c)
        self.up = nn.ConvTranspose1d(width, width, 4, stride=2, padding=1)
        self.up_block = FilmBlock(2 * width, width, c)
        self.final = nn.Sequential(ConvNormMish(width, width, 3), nn.Conv1d(width, action_dim, 1))

    def forward(self, sample, timestep, global_cond):
        x = sample.transpose(1, 2)  # [B, T, A] -> [B, A, T]
        cond = torch.cat([self.t_mlp(timestep_embedding(timestep, self.t_dim)), global_cond], -1)
        skip = self.down_block(x, cond)
        h = self.mid(self.down(skip), cond)
        h = self.up_block(torch.cat([self.up(h), skip], dim=1), cond)
        return self.final(h).transpose(1, 2)


def randomize_batchnorm(model, generator):
    # non-trivial running statistics, so the exported BatchNormalization does real work
    for m in model.modules():
        if isinstance(m, nn.BatchNorm2d):
            m.running_mean.copy_(torch.randn(m.num_features, generator=generator) * 0.2)
            m.running_var.copy_(torch.rand(m.num_features, generator=generator) + 0.5)
            m.weight.data.copy_(torch.rand(m.num_features, generator=generator) + 0.5)
            m.bias.data.copy_(torch.randn(m.num_features, generator=generator) * 0.1)


def export(model, args, names, out_path):
    dynamic = {name: {0: "batch"} for name in names}
    torch.onnx.export(model, args, str(out_path), opset_version=OPSET, dynamo=False,
                      input_names=names[:-1], output_names=names[-1:], dynamic_axes=dynamic)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=REPO / "tests" / "testdata" / "nn")
    out = parser.parse_args().out
    out.mkdir(parents=True, exist_ok=True)
    torch.manual_seed(0)
    gen = torch.Generator().manual_seed(1)

    cnn = SmallCnn()
    with torch.no_grad():
        randomize_batchnorm(cnn, gen)
    cnn.eval()
    x = torch.rand(2, 3, 24, 32, generator=gen)
    with torch.no_grad():
        y = cnn(x)
    export(cnn, (x,), ["x", "y"], out / "conv_cnn.onnx")
    np.save(out / "conv_cnn_x.npy", x.numpy())
    np.save(out / "conv_cnn_y.npy", y.numpy())

    unet = SmallUnet1d().eval()
    sample = torch.randn(2, 16, 4, generator=gen)
    timestep = torch.tensor([3, 71], dtype=torch.int64)
    cond = torch.randn(2, 8, generator=gen)
    with torch.no_grad():
        y = unet(sample, timestep, cond)
    export(unet, (sample, timestep, cond), ["sample", "timestep", "global_cond", "action"],
           out / "conv_unet.onnx")
    np.save(out / "conv_unet_sample.npy", sample.numpy())
    np.save(out / "conv_unet_timestep.npy", timestep.numpy())
    np.save(out / "conv_unet_cond.npy", cond.numpy())
    np.save(out / "conv_unet_y.npy", y.numpy())

    for f in sorted(out.glob("conv_*")):
        size = f.stat().st_size
        assert size < 200_000, f"{f} is {size} bytes; keep test files under 200 KB"
        print(f"{f.relative_to(REPO) if f.is_relative_to(REPO) else f}: {size} bytes")


if __name__ == "__main__":
    main()
