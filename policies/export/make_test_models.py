#!/usr/bin/env python3
"""Writes the small PyTorch test models of rsim's ONNX executor to tests/testdata/nn/.

Each model is exported with torch.onnx.export's TorchScript-based exporter (dynamo=False) at
opset 17 with a dynamic batch dimension, and saved with inputs and PyTorch's own outputs as .npy
files at two batch sizes. tests/nn/torch_models_test.cc runs rsim's executor on the committed
files (CI has no Python) and requires a relative error <= 1e-4 against PyTorch.

Models:
  mlp          Linear-ReLU-Linear-Tanh-Linear, obs [batch, 10] -> action [batch, 7]
  transformer  a pre-norm encoder block written out by hand: LayerNorm, 4-head attention with
               reshapes driven by the runtime batch size, softmax, exact GELU, residuals;
               x [batch, 8, 32] -> y [batch, 8, 32]
  torch_encoder  torch.nn.TransformerEncoderLayer (norm_first, GELU) followed by mean pooling and
               a linear head, as a policy would use it; x [batch, 8, 32] -> action [batch, 6]
  unsupported_ops  (onnx.helper, not PyTorch) a graph with three nodes rsim cannot run, for the
               tests of `rsim policy inspect` and of the executor's listing of unsupported ops

Usage: python policies/export/make_test_models.py [--out tests/testdata/nn] [--check-ort]
(--check-ort also runs each model in onnxruntime and prints the difference to PyTorch.)
"""

import argparse
import math
import pathlib

import numpy as np
import onnx
import torch
from torch import nn

OPSET = 17
BATCHES = (1, 3)


class Mlp(nn.Module):
    def __init__(self):
        super().__init__()
        self.fc1 = nn.Linear(10, 64)
        self.fc2 = nn.Linear(64, 64)
        self.head = nn.Linear(64, 7)

    def forward(self, obs):
        h = torch.relu(self.fc1(obs))
        h = torch.tanh(self.fc2(h))
        return self.head(h)


class EncoderBlock(nn.Module):
    """Pre-norm self-attention block; every shape but the batch is fixed."""

    def __init__(self, dim=32, heads=4, hidden=64):
        super().__init__()
        self.heads = heads
        self.head_dim = dim // heads
        self.norm1 = nn.LayerNorm(dim)
        self.qkv = nn.Linear(dim, 3 * dim)
        self.proj = nn.Linear(dim, dim)
        self.norm2 = nn.LayerNorm(dim)
        self.fc1 = nn.Linear(dim, hidden)
        self.fc2 = nn.Linear(hidden, dim)

    def forward(self, x):
        batch, tokens, dim = x.shape
        h = self.norm1(x)
        qkv = self.qkv(h).reshape(batch, tokens, 3, self.heads, self.head_dim)
        q, k, v = qkv.permute(2, 0, 3, 1, 4).unbind(0)
        scores = (q @ k.transpose(-2, -1)) / math.sqrt(self.head_dim)
        attn = torch.softmax(scores, dim=-1)
        mixed = (attn @ v).transpose(1, 2).reshape(batch, tokens, dim)
        x = x + self.proj(mixed)
        h = nn.functional.gelu(self.fc1(self.norm2(x)))  # exact (erf) GELU
        return x + self.fc2(h)


class TorchEncoderPolicy(nn.Module):
    def __init__(self, dim=32):
        super().__init__()
        self.encoder = nn.TransformerEncoderLayer(
            d_model=dim, nhead=4, dim_feedforward=64, dropout=0.0, activation="gelu",
            batch_first=True, norm_first=True)
        self.head = nn.Linear(dim, 6)

    def forward(self, x):
        return self.head(self.encoder(x).mean(dim=1))


def export(model, name, input_name, output_name, example, out_dir, check_ort):
    model.eval()
    path = out_dir / f"{name}.onnx"
    torch.onnx.export(
        model, (example,), str(path), dynamo=False, opset_version=OPSET,
        input_names=[input_name], output_names=[output_name],
        dynamic_axes={input_name: {0: "batch"}, output_name: {0: "batch"}})
    proto = onnx.load(str(path))
    entry = proto.metadata_props.add()
    entry.key, entry.value = "rsim.test_model", name
    onnx.checker.check_model(proto)
    onnx.save(proto, str(path))
    print(f"{path}: {path.stat().st_size} bytes, ir_version {proto.ir_version}, "
          f"opset {proto.opset_import[0].version}, torch {torch.__version__}")
    generator = torch.Generator().manual_seed(7)
    for batch in BATCHES:
        shape = (batch,) + tuple(example.shape[1:])
        x = torch.randn(shape, generator=generator)
        with torch.no_grad():
            y = model(x)
        np.save(out_dir / f"{name}_b{batch}_input.npy", x.numpy().astype(np.float32))
        np.save(out_dir / f"{name}_b{batch}_output.npy", y.numpy().astype(np.float32))
        if check_ort:
            import onnxruntime as ort
            session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
            (got,) = session.run(None, {input_name: x.numpy()})
            print(f"  batch {batch}: onnxruntime vs torch max abs diff "
                  f"{np.abs(got - y.numpy()).max():.3g}")


def write_unsupported(out_dir):
    from onnx import TensorProto, helper
    nodes = [
        helper.make_node("Relu", ["x"], ["r"], name="relu_ok"),
        helper.make_node("Det", ["r"], ["d"], name="det_node"),
        helper.make_node("NonZero", ["r"], ["nz"], name="nonzero_node"),
        helper.make_node("Frobnicate", ["r"], ["f"], name="custom_node", domain="com.example"),
    ]
    graph = helper.make_graph(
        nodes, "unsupported",
        [helper.make_tensor_value_info("x", TensorProto.FLOAT, [3, 3])],
        [helper.make_tensor_value_info("d", TensorProto.FLOAT, []),
         helper.make_tensor_value_info("nz", TensorProto.INT64, [2, None]),
         helper.make_tensor_value_info("f", TensorProto.FLOAT, [3, 3])])
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", OPSET),
                                                    helper.make_opsetid("com.example", 1)])
    model.ir_version = 8
    path = out_dir / "unsupported_ops.onnx"
    onnx.save(model, str(path))
    print(f"{path}: {path.stat().st_size} bytes")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    root = pathlib.Path(__file__).resolve().parents[2]
    parser.add_argument("--out", type=pathlib.Path, default=root / "tests" / "testdata" / "nn")
    parser.add_argument("--check-ort", action="store_true")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    torch.manual_seed(0)
    # the fused fast path of nn.TransformerEncoderLayer does not export; use the plain one
    torch.backends.mha.set_fastpath_enabled(False)
    export(Mlp(), "mlp", "obs", "action", torch.zeros(2, 10), args.out, args.check_ort)
    export(EncoderBlock(), "transformer", "x", "y", torch.zeros(2, 8, 32), args.out,
           args.check_ort)
    export(TorchEncoderPolicy(), "torch_encoder", "x", "action", torch.zeros(2, 8, 32), args.out,
           args.check_ort)
    write_unsupported(args.out)


if __name__ == "__main__":
    main()
