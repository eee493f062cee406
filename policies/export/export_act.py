"""Exports a trained ACT-style checkpoint (train_act.py) to the ONNX file an rSkill ships.

    python policies/export/export_act.py --run policies/export/runs/act_aloha \
        --out rskills/act-aloha/act.onnx

The graph follows rsim's I/O contract (docs/onnx.md): inputs named by the manifest's feature keys,
`observation.state` [batch, n_dof] float32 in action units and `observation.images.<camera>`
[batch, 3, H, W] float32 in [0, 1]; output `action` [batch, chunk_size, n_dof]; the batch axis is
dynamic; normalisation lives inside. Opset 17. The model's metadata_props carry what rsim checks
at load (rsim.policy, rsim.chunk_size, rsim.n_dof) and the provenance (training configuration,
dataset digest, checkpoint step and digest). A provenance.json is written beside the model, and
--test-io DIR writes a sample input with PyTorch's output as .npy files for rsim's tests.
"""

import argparse
import hashlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import onnx
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from act_model import ActPolicy  # noqa: E402


class Exported(torch.nn.Module):
    def __init__(self, policy):
        super().__init__()
        self.policy = policy

    def forward(self, state, image):
        return self.policy(state, image)


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", required=True, help="train_act.py run folder")
    parser.add_argument("--out", required=True, help="ONNX file to write")
    parser.add_argument("--camera", default="top")
    parser.add_argument("--test-io", help="folder for a sample input and PyTorch's output (.npy)")
    args = parser.parse_args()

    run = Path(args.run)
    checkpoint = torch.load(run / "checkpoint.pt", weights_only=False)
    config = checkpoint["config"]
    n_dof, (height, width) = checkpoint["n_dof"], checkpoint["image_hw"]
    policy = ActPolicy(n_dof, (height, width), config["chunk"], dim=config["dim"],
                       keypoints=config.get("keypoints", 0),
                       aux_outputs=len(config.get("aux_steps", [])) * n_dof)
    policy.load_state_dict(checkpoint["model"])
    policy.eval()
    model = Exported(policy).eval()

    image_key = f"observation.images.{args.camera}"
    generator = torch.Generator().manual_seed(0)
    state = torch.randn(2, n_dof, generator=generator) * policy.state_std + policy.state_mean
    image = torch.rand(2, 3, height, width, generator=generator)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    torch.onnx.export(model, (state, image), str(out), dynamo=False, opset_version=17,
                      input_names=["observation.state", image_key], output_names=["action"],
                      dynamic_axes={"observation.state": {0: "batch"}, image_key: {0: "batch"},
                                    "action": {0: "batch"}})

    revision = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], capture_output=True,
                              text=True, cwd=Path(__file__).parent).stdout.strip() or "unknown"
    provenance = {
        "policy": "act",
        "checkpoint_step": checkpoint["step"],
        "checkpoint_sha256": sha256(run / "checkpoint.pt"),
        "training_config": config,
        "dataset_sha256": config["data_sha256"],
        "git_revision": revision,
        "torch": torch.__version__,
        "onnx": onnx.__version__,
    }
    proto = onnx.load(str(out))
    # torch's exporter loses the chunk axis through the queries' expand(); it is known, so the
    # output is declared exactly as rsim's contract reads it: [batch, chunk_size, n_dof].
    action_dims = proto.graph.output[0].type.tensor_type.shape.dim
    action_dims[1].Clear()
    action_dims[1].dim_value = config["chunk"]
    action_dims[2].Clear()
    action_dims[2].dim_value = n_dof
    for key, value in (("rsim.policy", "act"), ("rsim.chunk_size", str(config["chunk"])),
                       ("rsim.n_dof", str(n_dof)), ("rsim.image_key", image_key),
                       ("rsim.provenance", json.dumps(provenance, sort_keys=True))):
        entry = proto.metadata_props.add()
        entry.key, entry.value = key, value
    proto.producer_name = "rsim policies/export/export_act.py"
    onnx.checker.check_model(proto)
    onnx.save(proto, str(out))
    provenance["onnx_sha256"] = sha256(out)
    (out.parent / "provenance.json").write_text(json.dumps(provenance, indent=2) + "\n")

    with torch.no_grad():
        expected = model(state, image).numpy()
    try:
        import onnxruntime
        session = onnxruntime.InferenceSession(str(out), providers=["CPUExecutionProvider"])
        got = session.run(None, {"observation.state": state.numpy(), image_key: image.numpy()})[0]
        error = np.abs(got - expected).max() / max(1e-12, np.abs(expected).max())
        print(f"onnxruntime vs torch: max relative error {error:.2e}")
    except ImportError:
        print("onnxruntime not installed: skipped the cross-check")
    if args.test_io:
        folder = Path(args.test_io)
        folder.mkdir(parents=True, exist_ok=True)
        np.save(folder / "observation.state.npy", state.numpy()[:1])
        np.save(folder / f"{image_key}.npy", image.numpy()[:1])
        np.save(folder / "action.npy", expected[:1])
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB), step {checkpoint['step']}")


if __name__ == "__main__":
    main()
