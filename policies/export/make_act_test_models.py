"""Writes the small ACT-style ONNX models rsim's tests run (tests/testdata/onnx_skills/).

    .venv-export/bin/python policies/export/make_act_test_models.py

Each is act_model.ActPolicy with random weights (seeded), narrow enough to commit, exported the
way export_act.py exports a trained one, with (for tiny_act) a sample input and PyTorch's output beside it:
  tiny_act.onnx          ALOHA's contract: state [b, 14], top camera [b, 3, 96, 128], action
                         [b, 50, 14] (act-aloha's chunk_size);
  tiny_act_chunk10.onnx  the same with a 10-step chunk: breaks a chunk_size 50 manifest.
"""

import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from act_model import ActPolicy  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "tests" / "testdata" / "onnx_skills"


def export(name, chunk, seed, with_io):
    torch.manual_seed(seed)
    policy = ActPolicy(14, (96, 128), chunk, dim=32, heads=2, hidden=64, encoder_layers=1,
                       decoder_layers=1, channels=(8, 8, 16)).eval()
    generator = torch.Generator().manual_seed(seed)
    policy.set_stats(torch.rand(14, generator=generator), 0.5 + torch.rand(14, generator=generator),
                     torch.rand(14, generator=generator), 0.5 + torch.rand(14, generator=generator))
    state = torch.rand(1, 14, generator=generator)
    image = torch.rand(1, 3, 96, 128, generator=generator)
    path = OUT / f"{name}.onnx"
    torch.onnx.export(policy, (state, image), str(path), dynamo=False, opset_version=17,
                      input_names=["observation.state", "observation.images.top"],
                      output_names=["action"],
                      dynamic_axes={"observation.state": {0: "batch"},
                                    "observation.images.top": {0: "batch"},
                                    "action": {0: "batch"}})
    import onnx
    proto = onnx.load(str(path))
    dims = proto.graph.output[0].type.tensor_type.shape.dim
    dims[1].Clear()
    dims[1].dim_value = chunk
    dims[2].Clear()
    dims[2].dim_value = 14
    onnx.save(proto, str(path))
    with torch.no_grad():
        action = policy(state, image).numpy()
    print(f"{path.relative_to(ROOT)}: {path.stat().st_size / 1e3:.0f} kB, action {action.shape}")
    if not with_io:
        return
    np.save(OUT / f"{name}.observation.state.npy", state.numpy())
    np.save(OUT / f"{name}.observation.images.top.npy", image.numpy())
    np.save(OUT / f"{name}.action.npy", action)


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    export("tiny_act", 50, 1, with_io=True)
    export("tiny_act_chunk10", 10, 2, with_io=False)


if __name__ == "__main__":
    main()
