"""The executor benchmark's model set, made by the export tools from lerobot's own code: the
networks people ship, which `rsim bench --onnx-only` and policy_benchmark time against ONNX
Runtime. Run in .venv-lerobot (scripts/lerobot/setup_venv.sh); about two minutes, 400 MB:

    .venv-lerobot/bin/python tests/benchmark/make_models.py [--out tests/benchmark/models]

Writes OUT/models.json and one folder per model with model.onnx and a seeded sample input per
model input (.npy):

    lerobot_act_480x640   lerobot 0.4.4's ACT at its default sizes (ResNet-18, 51.6 M
                          parameters, chunk 100), one 480x640 camera: make_checkpoint.py
                          --full-size, then import_lerobot.py (which checks it against lerobot)
    lerobot_act_240x320   the same at 240x320
    resnet18_480x640      that ACT's image encoder alone (lerobot's ResNet-18 backbone with its
                          frozen batch norms, to layer 4), exported from the same checkpoint
    lerobot_diffusion_unet  lerobot's Diffusion Policy denoiser at its default U-Net sizes
                          (down_dims 512, 1024, 2048, horizon 16), 96x96 camera:
                          import_lerobot.py's denoiser

The fifth model of the set is rsim's in-tree ACT, rskills/act-aloha/act.onnx on its test_io
sample, which `rsim bench` measures from where it ships (onnx_vs_onnxruntime).
Weights are random (no hub access here): timing does not depend on their values.
"""

import argparse
import json
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import onnx
import torch

ROOT = pathlib.Path(__file__).resolve().parents[2]
PYTHON = sys.executable


def run(*args: str) -> None:
    print("make_models:", " ".join(args), flush=True)
    subprocess.run(list(args), check=True)


def sample_inputs(model_file: pathlib.Path, folder: pathlib.Path, seed: int) -> dict:
    """A seeded .npy per graph input (symbolic dimensions as 1), named by the input."""
    rng = np.random.default_rng(seed)
    model = onnx.load(str(model_file), load_external_data=False)
    initializers = {i.name for i in model.graph.initializer}
    inputs = {}
    for value in model.graph.input:
        if value.name in initializers:
            continue
        shape = [d.dim_value if d.dim_value > 0 else 1 for d in value.type.tensor_type.shape.dim]
        elem = value.type.tensor_type.elem_type
        if elem == onnx.TensorProto.FLOAT:
            array = rng.random(shape, dtype=np.float32)
        elif elem == onnx.TensorProto.INT64:
            array = np.full(shape, 10, dtype=np.int64)  # a diffusion timestep
        else:
            raise SystemExit(f"make_models: {model_file}: input {value.name} has element type "
                             f"{elem}; expected float32 or int64")
        file = folder / (value.name + ".npy")
        np.save(file, array)
        inputs[value.name] = str(file.relative_to(folder.parent))
    return inputs


def lerobot_skill(work: pathlib.Path, name: str, embodiment: str, *checkpoint_args: str):
    """A checkpoint lerobot itself makes, imported as an rSkill for `embodiment`."""
    checkpoint = work / (name + "_checkpoint")
    skill = work / (name + "_skill")
    run(PYTHON, str(ROOT / "scripts/lerobot/make_checkpoint.py"), str(checkpoint), *checkpoint_args)
    run(PYTHON, str(ROOT / "policies/export/import_lerobot.py"), str(checkpoint),
        "--embodiment", embodiment, "--out", str(skill))
    return skill


def export_backbone(checkpoint: pathlib.Path, out: pathlib.Path, height: int, width: int) -> None:
    """The ACT checkpoint's image encoder alone: lerobot's backbone, as ACT's forward runs it."""
    from lerobot.policies.act.modeling_act import ACTPolicy

    policy = ACTPolicy.from_pretrained(str(checkpoint)).eval()

    class Backbone(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.backbone = policy.model.backbone

        def forward(self, image):
            return self.backbone(image)["feature_map"]

    image = torch.rand(1, 3, height, width)
    torch.onnx.export(Backbone().eval(), (image,), str(out), opset_version=17,
                      input_names=["image"], output_names=["feature_map"], dynamo=False)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "tests/benchmark/models")
    args = parser.parse_args()
    out = args.out.resolve()
    work = out / "work"
    shutil.rmtree(out, ignore_errors=True)
    work.mkdir(parents=True)
    models = []

    def add(name: str, onnx_file: pathlib.Path, calls: int, made_by: str, seed: int):
        folder = out / name
        folder.mkdir()
        shutil.copy(onnx_file, folder / "model.onnx")
        models.append({"name": name, "model": f"{name}/model.onnx",
                       "inputs": sample_inputs(folder / "model.onnx", folder, seed),
                       "calls": calls, "made_by": made_by})

    act = ("--chunk-size", "100", "--n-action-steps", "100", "--full-size")
    for height, width, calls in ((480, 640, 10), (240, 320, 20)):
        name = f"lerobot_act_{height}x{width}"
        skill = lerobot_skill(work, name, "aloha", "--height", str(height), "--width", str(width),
                              *act)
        add(name, skill / "model.onnx", calls,
            f"make_checkpoint.py --height {height} --width {width} {' '.join(act)}; "
            "import_lerobot.py --embodiment aloha", seed=height)
        if height == 480:
            backbone = work / "resnet18.onnx"
            export_backbone(work / (name + "_checkpoint"), backbone, height, width)
            add("resnet18_480x640", backbone, 10,
                "the backbone of lerobot_act_480x640's checkpoint, torch.onnx opset 17", seed=1)
    skill = lerobot_skill(work, "lerobot_diffusion", "pusht", "--type", "diffusion", "--height", "96",
                          "--width", "96", "--down-dims", "512,1024,2048", "--state-dim", "2",
                          "--chunk-size", "16", "--n-action-steps", "8", "--camera",
                          "observation.image")
    add("lerobot_diffusion_unet", skill / "denoiser.onnx", 20,
        "make_checkpoint.py --type diffusion --height 96 --width 96 --down-dims 512,1024,2048 "
        "--state-dim 2 --chunk-size 16 --n-action-steps 8 --camera observation.image; "
        "import_lerobot.py --embodiment pusht: "
        "its denoiser.onnx", seed=2)
    shutil.rmtree(work)
    (out / "models.json").write_text(json.dumps({"schema": "rsim-benchmark-models/1",
                                                 "models": models}, indent=2) + "\n")
    print(f"make_models: wrote {len(models)} models to {out}")


if __name__ == "__main__":
    main()
