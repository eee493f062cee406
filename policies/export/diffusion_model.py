"""A small Diffusion Policy (Chi et al. 2023) for rsim: a CNN observation encoder and a 1-D
conditional UNet denoiser over the action chunk, exported as the two ONNX files rsim's C++
sampler drives (docs/onnx.md, "Diffusion policies").

Kept from the paper's CNN variant: FiLM-conditioned residual 1-D convolution blocks with
GroupNorm and Mish, a down/up UNet over the time axis of the chunk, a sinusoidal timestep
embedding, epsilon prediction with the squared-cosine schedule. Narrowed for two CPU cores: a
four-layer CNN instead of ResNet-18, one observation step, channels (32, 64, 128).
"""

import math

import torch
from torch import nn

from act_model import SpatialSoftmax


class SinusoidalEmbedding(nn.Module):
    def __init__(self, dim: int):
        super().__init__()
        half = dim // 2
        self.register_buffer(
            "freqs", torch.exp(torch.arange(half, dtype=torch.float32) * (-math.log(10000.0) / (half - 1))))

    def forward(self, timestep):
        angles = timestep.float().unsqueeze(1) * self.freqs.unsqueeze(0)
        return torch.cat([angles.sin(), angles.cos()], dim=1)


class ResidualBlock(nn.Module):
    """Two Conv1d-GroupNorm-Mish layers; the condition scales and shifts the first (FiLM)."""

    def __init__(self, cin, cout, cond_dim, kernel=5, groups=8):
        super().__init__()
        self.conv1 = nn.Sequential(nn.Conv1d(cin, cout, kernel, padding=kernel // 2),
                                   nn.GroupNorm(groups, cout), nn.Mish())
        self.conv2 = nn.Sequential(nn.Conv1d(cout, cout, kernel, padding=kernel // 2),
                                   nn.GroupNorm(groups, cout), nn.Mish())
        self.film = nn.Sequential(nn.Mish(), nn.Linear(cond_dim, 2 * cout))
        self.skip = nn.Conv1d(cin, cout, 1) if cin != cout else nn.Identity()
        self.cout = cout

    def forward(self, x, cond):
        h = self.conv1(x)
        film = self.film(cond).unsqueeze(-1)
        h = h * film[:, :self.cout] + film[:, self.cout:]
        return self.conv2(h) + self.skip(x)


class ConditionalUnet1D(nn.Module):
    def __init__(self, action_dim, cond_dim, channels=(32, 64, 128), time_dim=64):
        super().__init__()
        self.time = nn.Sequential(SinusoidalEmbedding(time_dim), nn.Linear(time_dim, 4 * time_dim),
                                  nn.Mish(), nn.Linear(4 * time_dim, time_dim))
        cond = cond_dim + time_dim
        dims = [action_dim] + list(channels)
        self.down = nn.ModuleList()
        for i, (a, b) in enumerate(zip(dims[:-1], dims[1:])):
            last = i == len(channels) - 1
            self.down.append(nn.ModuleList([
                ResidualBlock(a, b, cond), ResidualBlock(b, b, cond),
                nn.Conv1d(b, b, 3, stride=2, padding=1) if not last else nn.Identity()]))
        self.mid = nn.ModuleList([ResidualBlock(dims[-1], dims[-1], cond),
                                  ResidualBlock(dims[-1], dims[-1], cond)])
        self.up = nn.ModuleList()
        for b, a in reversed(list(zip(dims[1:-1], dims[2:]))):
            self.up.append(nn.ModuleList([
                ResidualBlock(2 * a, b, cond), ResidualBlock(b, b, cond),
                nn.ConvTranspose1d(b, b, 4, stride=2, padding=1)]))
        self.final = nn.Sequential(nn.Conv1d(channels[0], channels[0], 5, padding=2),
                                   nn.GroupNorm(8, channels[0]), nn.Mish(),
                                   nn.Conv1d(channels[0], action_dim, 1))

    def forward(self, noisy_action, timestep, global_cond):
        """noisy_action [B, T, A], timestep [B] int64, global_cond [B, C] -> epsilon [B, T, A]."""
        x = noisy_action.transpose(1, 2)
        cond = torch.cat([self.time(timestep), global_cond], dim=1)
        skips = []
        for block1, block2, downsample in self.down:
            x = block2(block1(x, cond), cond)
            skips.append(x)
            x = downsample(x)
        for block in self.mid:
            x = block(x, cond)
        for block1, block2, upsample in self.up:
            x = torch.cat([x, skips.pop()], dim=1)
            x = upsample(block2(block1(x, cond), cond))
        return self.final(x).transpose(1, 2)


class ObservationEncoder(nn.Module):
    """state [B, S] (action units) and image [B, 3, H, W] in [0, 1] -> global_cond [B, C]."""

    def __init__(self, state_dim, image_hw, cond_dim=128):
        super().__init__()
        self.cnn = nn.Sequential(
            nn.Conv2d(3, 32, 5, stride=2, padding=2), nn.GroupNorm(8, 32), nn.Mish(),
            nn.Conv2d(32, 64, 3, stride=2, padding=1), nn.GroupNorm(8, 64), nn.Mish(),
            nn.Conv2d(64, 64, 3, stride=2, padding=1), nn.GroupNorm(8, 64), nn.Mish(),
            nn.Conv2d(64, 64, 3, stride=2, padding=1), nn.Mish())
        h, w = image_hw
        for _ in range(4):
            h, w = (h + 1) // 2, (w + 1) // 2
        self.project = nn.Linear(64 * h * w + state_dim, cond_dim)
        self.register_buffer("state_low", torch.zeros(state_dim))
        self.register_buffer("state_high", torch.ones(state_dim))

    def forward(self, state, image):
        state_n = (state - self.state_low) / (self.state_high - self.state_low) * 2 - 1
        features = self.cnn(image - 0.5).flatten(1)
        return self.project(torch.cat([features, state_n], dim=1))


class KeypointEncoder(nn.Module):
    """state [B, S] and image [B, 3, H, W] in [0, 1] -> global_cond [B, C], through K learned
    keypoints (Diffusion Policy's spatial softmax) on a three-layer CNN at stride 4.

    The shipped diffusion-pusht's encoder: it is about half the cost of ObservationEncoder to
    train on two CPU cores, and a PushT policy needs where the block and its bar are, which is what
    a keypoint says, more than what a pooled feature map says."""

    def __init__(self, state_dim, image_hw, cond_dim=128, channels=32, keypoints=32):
        super().__init__()
        self.cnn = nn.Sequential(
            nn.Conv2d(3, channels, 5, stride=2, padding=2), nn.ReLU(),
            nn.Conv2d(channels, channels, 3, stride=2, padding=1), nn.ReLU(),
            nn.Conv2d(channels, channels, 3, padding=1), nn.ReLU())
        h, w = image_hw
        self.keypoints = SpatialSoftmax(channels, keypoints, ((h + 3) // 4, (w + 3) // 4))
        self.project = nn.Sequential(nn.Linear(2 * keypoints + state_dim, cond_dim), nn.Mish(),
                                     nn.Linear(cond_dim, cond_dim))
        self.register_buffer("state_low", torch.zeros(state_dim))
        self.register_buffer("state_high", torch.ones(state_dim))

    def forward(self, state, image):
        state_n = (state - self.state_low) / (self.state_high - self.state_low) * 2 - 1
        points = self.keypoints(self.cnn(image - 0.5)).flatten(1)
        return self.project(torch.cat([points, state_n], dim=1))
