"""A small ACT-style policy for rsim (Zhao et al. 2023, "Action Chunking with Transformers").

What it keeps from ACT: a convolutional image encoder whose feature map becomes transformer tokens
beside a state token, a transformer encoder over them, and a DETR-style decoder whose chunk_size
learned queries each predict one future action; trained with an L1 loss on normalised actions and
run with temporal ensembling. What it leaves out, to train on two CPU cores: the ResNet-18
backbone (four narrow strided convolutions instead) and the CVAE style variable (rsim's scripted
demonstrations are deterministic given the scene, so the latent has nothing to explain).

What it adds (keypoints > 0): a spatial-softmax head (Levine et al. 2016, as robomimic and
Diffusion Policy use it) whose expected (x, y) per heat map become extra tokens. At 128x96 the
cube is a few pixels wide, and the stride-16 tokens alone placed the grasp about a gripper width
off. The heat maps are a 1x1 convolution of the normalised image itself, at full resolution,
with a learned sharpness: on the stride-4 features they stayed on static scenery. A plan head
predicts, from the keypoints alone, the demonstration's actions at the grasp (aux_outputs, an
auxiliary loss that only the cube's place in the image can lower), and that prediction is added
to every action query. Without that short path the decoder ignored the image: the joint state
already predicts most of a chunk, so every episode got the mean reach.

Attention is written out (Linear, MatMul, Softmax) rather than taken from nn.MultiheadAttention so
the exported ONNX graph holds only the ops rsim's executor implements, whatever torch's fast paths
do. Normalisation statistics are buffers: the exported model takes raw state (action units) and
images in [0, 1], and returns actions in action units.
"""

import math

import torch
from torch import nn


class Attention(nn.Module):
    def __init__(self, dim: int, heads: int):
        super().__init__()
        self.heads = heads
        self.head_dim = dim // heads
        self.q = nn.Linear(dim, dim)
        self.k = nn.Linear(dim, dim)
        self.v = nn.Linear(dim, dim)
        self.out = nn.Linear(dim, dim)

    def _split(self, x):  # [B, T, D] -> [B, H, T, Dh]
        b, t, _ = x.shape
        return x.reshape(b, t, self.heads, self.head_dim).transpose(1, 2)

    def forward(self, query, context):
        q, k, v = self._split(self.q(query)), self._split(self.k(context)), self._split(self.v(context))
        weights = torch.softmax(q @ k.transpose(-2, -1) * (1.0 / math.sqrt(self.head_dim)), dim=-1)
        mixed = (weights @ v).transpose(1, 2)
        return self.out(mixed.reshape(query.shape[0], query.shape[1], -1))


class FeedForward(nn.Module):
    def __init__(self, dim: int, hidden: int, dropout: float):
        super().__init__()
        self.net = nn.Sequential(nn.Linear(dim, hidden), nn.ReLU(), nn.Dropout(dropout),
                                 nn.Linear(hidden, dim))

    def forward(self, x):
        return self.net(x)


class EncoderLayer(nn.Module):
    """Pre-norm self-attention + feed-forward."""

    def __init__(self, dim, heads, hidden, dropout):
        super().__init__()
        self.norm1, self.norm2 = nn.LayerNorm(dim), nn.LayerNorm(dim)
        self.attn = Attention(dim, heads)
        self.ff = FeedForward(dim, hidden, dropout)
        self.drop = nn.Dropout(dropout)

    def forward(self, x, pos):
        h = self.norm1(x)
        x = x + self.drop(self.attn(h + pos, h + pos))
        return x + self.drop(self.ff(self.norm2(x)))


class DecoderLayer(nn.Module):
    """Pre-norm self-attention over the queries, cross-attention to the encoder, feed-forward."""

    def __init__(self, dim, heads, hidden, dropout):
        super().__init__()
        self.norm1, self.norm2, self.norm3 = nn.LayerNorm(dim), nn.LayerNorm(dim), nn.LayerNorm(dim)
        self.self_attn = Attention(dim, heads)
        self.cross_attn = Attention(dim, heads)
        self.ff = FeedForward(dim, hidden, dropout)
        self.drop = nn.Dropout(dropout)

    def forward(self, x, query_pos, memory, memory_pos):
        h = self.norm1(x)
        x = x + self.drop(self.self_attn(h + query_pos, h + query_pos))
        h = self.norm2(x)
        x = x + self.drop(self.cross_attn(h + query_pos, memory + memory_pos))
        return x + self.drop(self.ff(self.norm3(x)))


class SpatialSoftmax(nn.Module):
    """[B, C, h, w] -> [B, K, 2]: the expected (x, y) in [-1, 1] of K learned heat maps, each a
    1x1 convolution of the input times a learned sharpness."""

    def __init__(self, channels: int, keypoints: int, hw: tuple):
        super().__init__()
        self.heat = nn.Conv2d(channels, keypoints, 1)
        self.log_sharpness = nn.Parameter(torch.zeros(keypoints))
        h, w = hw
        ys, xs = torch.meshgrid(torch.linspace(-1, 1, h), torch.linspace(-1, 1, w), indexing="ij")
        self.register_buffer("grid", torch.stack([xs.reshape(-1), ys.reshape(-1)], dim=1))

    def forward(self, features):
        sharpness = 4.0 * self.log_sharpness.exp().reshape(1, -1, 1)
        heat = self.heat(features).flatten(2) * sharpness  # [B, K, h*w]
        return torch.softmax(heat, dim=-1) @ self.grid  # [B, K, 2]


class ActPolicy(nn.Module):
    def __init__(self, n_dof: int, image_hw: tuple, chunk_size: int, dim: int = 128, heads: int = 4,
                 hidden: int = 256, encoder_layers: int = 2, decoder_layers: int = 2,
                 dropout: float = 0.1, channels: tuple = (16, 32, 64), keypoints: int = 0,
                 aux_outputs: int = 0):
        super().__init__()
        self.n_dof, self.chunk_size = n_dof, chunk_size
        c1, c2, c3 = channels
        # The stem and the head are split so the spatial softmax can read the stride-4 map.
        self.stem = nn.Sequential(
            nn.Conv2d(3, c1, 5, stride=2, padding=2), nn.ReLU(),
            nn.Conv2d(c1, c2, 3, stride=2, padding=1), nn.ReLU())
        self.head = nn.Sequential(
            nn.Conv2d(c2, c3, 3, stride=2, padding=1), nn.ReLU(),
            nn.Conv2d(c3, dim, 3, stride=2, padding=1), nn.ReLU())
        self.keypoints = SpatialSoftmax(3, keypoints, image_hw) if keypoints else None
        self.keypoint_in = nn.Linear(2, dim) if keypoints else None
        self.aux = (nn.Sequential(nn.Linear(2 * keypoints, 256), nn.ReLU(),
                                  nn.Linear(256, aux_outputs))
                    if keypoints and aux_outputs else None)
        self.plan_in = nn.Linear(aux_outputs, dim) if self.aux is not None else None
        h, w = image_hw
        for _ in range(4):
            h, w = (h + 1) // 2, (w + 1) // 2
        # Feature-map cells, the state token and one token per keypoint.
        self.tokens = h * w + 1 + keypoints
        self.state_in = nn.Linear(n_dof, dim)
        self.memory_pos = nn.Parameter(torch.randn(1, self.tokens, dim) * 0.02)
        self.query = nn.Parameter(torch.randn(1, chunk_size, dim) * 0.02)
        self.query_pos = nn.Parameter(torch.randn(1, chunk_size, dim) * 0.02)
        self.encoder = nn.ModuleList(EncoderLayer(dim, heads, hidden, dropout)
                                     for _ in range(encoder_layers))
        self.decoder = nn.ModuleList(DecoderLayer(dim, heads, hidden, dropout)
                                     for _ in range(decoder_layers))
        self.final_norm = nn.LayerNorm(dim)
        self.action_out = nn.Linear(dim, n_dof)
        # Normalisation statistics, set from the dataset before training (set_stats).
        self.register_buffer("state_mean", torch.zeros(n_dof))
        self.register_buffer("state_std", torch.ones(n_dof))
        self.register_buffer("action_mean", torch.zeros(n_dof))
        self.register_buffer("action_std", torch.ones(n_dof))
        self.register_buffer("image_mean", torch.full((1, 3, 1, 1), 0.5))
        self.register_buffer("image_std", torch.ones(1, 3, 1, 1))

    def set_stats(self, state_mean, state_std, action_mean, action_std, image_mean=None,
                  image_std=None):
        for name, value in (("state_mean", state_mean), ("state_std", state_std),
                            ("action_mean", action_mean), ("action_std", action_std),
                            ("image_mean", image_mean), ("image_std", image_std)):
            if value is not None:
                buffer = getattr(self, name)
                buffer.copy_(torch.as_tensor(value, dtype=torch.float32).reshape(buffer.shape))

    def auxiliary(self, image):
        """The auxiliary head's prediction [B, aux_outputs] from the image's keypoints alone."""
        keypoints = self.keypoints((image - self.image_mean) / self.image_std)
        return self.aux(keypoints.flatten(1))

    def normalized(self, state, image):
        """Predicted actions [B, chunk, n_dof] in normalised units (the training target's)."""
        normalised = (image - self.image_mean) / self.image_std
        tokens = self.head(self.stem(normalised)).flatten(2).transpose(1, 2)  # [B, h*w, D]
        state_token = self.state_in((state - self.state_mean) / self.state_std).unsqueeze(1)
        parts = [state_token, tokens]
        plan = None
        if self.keypoints is not None:
            keypoints = self.keypoints(normalised)  # [B, K, 2]
            parts.append(self.keypoint_in(keypoints))  # [B, K, D]
            if self.aux is not None:
                # The plan is trained by the auxiliary loss only (detached here).
                plan = self.plan_in(self.aux(keypoints.flatten(1)).detach()).unsqueeze(1)
        memory = torch.cat(parts, dim=1)
        for layer in self.encoder:
            memory = layer(memory, self.memory_pos)
        x = self.query.expand(state.shape[0], -1, -1)
        if plan is not None:
            x = x + plan
        for layer in self.decoder:
            x = layer(x, self.query_pos, memory, self.memory_pos)
        return self.action_out(self.final_norm(x))

    def forward(self, state, image):
        """state [B, n_dof] in action units, image [B, 3, H, W] in [0, 1] -> [B, chunk, n_dof]."""
        return self.normalized(state, image) * self.action_std + self.action_mean
