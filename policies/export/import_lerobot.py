"""Turns a lerobot checkpoint (a folder `save_pretrained` wrote) into an rSkill rsim runs.

    .venv-lerobot/bin/python policies/export/import_lerobot.py CHECKPOINT_DIR --embodiment E \\
        --out rskills/NAME [--name OWNER/NAME] [--license L] [--rsim build/eval/rsim]

It reads the checkpoint as lerobot 0.4 writes it (config.json, model.safetensors, and the
processor pipelines policy_preprocessor.json / policy_postprocessor.json with their statistics),
checks its features against the embodiment's robot file before any export work (policy type,
state and action dimensions, every camera), then writes OUT/model.onnx in rsim's I/O contract
(docs/onnx.md) with lerobot's own pre-processor (normalisation) and post-processor
(unnormalisation) traced into it, so that rsim's call on raw observations is lerobot's
pre-processor -> policy -> post-processor; OUT/rskill.yaml from the features; and
OUT/provenance.json with the checkpoint's file hashes and the conversion's checks: the exported
model against lerobot's own inference on the same inputs, in onnxruntime and in `rsim policy run`,
and one episode's worth of observations through lerobot's select_action (its action queue or its
temporal ensembler) against `rsim replay` of the staged skill (rsim's chunk schedule). A check
that differs by more than --tolerance (1e-4 relative) writes nothing. Finally it runs
`rsim validate` and `rsim check --skill OUT` and prints their verdicts.

Supported: ACT (chunking, n_action_steps and temporal ensembling carried over) and Diffusion
Policy: lerobot's observation encoder (normalisation, ResNet with spatial softmax, the state)
becomes OUT/encoder.onnx, its U-Net OUT/denoiser.onnx, whose metadata carries the noise scheduler
(DDPM or DDIM: type, train steps, beta schedule, prediction type, clipping, inference steps), the
unnormalisation and the observation history (n_obs_steps: rsim.observation_history,
docs/onnx.md). Its episode check injects rsim's noise stream (the initial sample and DDPM's
per-step draws) into lerobot's sampler. A checkpoint older than lerobot 0.4, which keeps its
normalisation buffers inside model.safetensors and has no processor files, is first migrated by
lerobot's own lerobot.processor.migrate_policy_normalization into the scratch folder. Run in
.venv-lerobot (scripts/lerobot/setup_venv.sh).
"""

import argparse
import hashlib
import json
import math
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import warnings

import numpy as np
import yaml

SUPPORTED = ("act", "diffusion")
ROOT = pathlib.Path(__file__).resolve().parents[2]


class Refused(Exception):
    """A checkpoint rsim cannot import as asked; nothing has been written."""


def sha256(path: pathlib.Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def features(config: dict, kind: str) -> dict:
    """{key: shape} of the config's input or output features of one lerobot FeatureType."""
    out = {}
    for key, feature in {**config.get("input_features", {}),
                         **config.get("output_features", {})}.items():
        if feature.get("type") == kind:
            out[key] = tuple(feature["shape"])
    return out


def check_fit(checkpoint: pathlib.Path, config: dict, embodiment: str) -> dict:
    """The robot file's interface, after refusing every way the checkpoint does not fit it."""
    problems = []
    policy_type = config.get("type")
    if policy_type not in SUPPORTED:
        problems.append(f"{checkpoint / 'config.json'}: type: unsupported policy type "
                        f"{policy_type!r}; expected one of {', '.join(SUPPORTED)}")
    if policy_type == "diffusion":
        problems += diffusion_problems(checkpoint / "config.json", config)
    if not (checkpoint / "policy_preprocessor.json").is_file() and not legacy(checkpoint):
        problems.append(f"{checkpoint}: no policy_preprocessor.json and no normalisation buffers "
                        "in model.safetensors; expected lerobot 0.4's processor files, or an "
                        "older checkpoint's normalize_inputs / unnormalize_outputs buffers")
    robot_file = ROOT / "embodiments" / embodiment / "robot.yaml"
    if not robot_file.is_file():
        known = sorted(p.parent.name for p in (ROOT / "embodiments").glob("*/robot.yaml"))
        raise Refused(f"--embodiment: no embodiment {embodiment!r}; expected one of "
                      f"{', '.join(known)}")
    robot = yaml.safe_load(robot_file.read_text())
    cameras = {c["vla_feature_key"]: c for c in robot.get("cameras", [])}
    groups = {g["group"]: g for g in robot.get("action_groups", [])}
    state_key = robot.get("state", {}).get("vla_feature_key", "observation.state")
    state_group = groups.get(robot.get("state", {}).get("group"))
    state_dim = state_group["n_dof"] if state_group else None
    action_dim = sum(g["n_dof"] for g in groups.values())

    for key, shape in features(config, "STATE").items():
        if key != state_key:
            problems.append(f"state feature {key!r}: {embodiment}'s state is {state_key!r}")
        elif shape != (state_dim,):
            problems.append(f"state feature {key!r} has shape {list(shape)}; {embodiment}'s "
                            f"state has {state_dim} values")
    for key, shape in features(config, "VISUAL").items():
        if key not in cameras:
            problems.append(f"camera {key!r}: the {embodiment} scene has no such camera; it has "
                            f"{', '.join(sorted(cameras)) or 'none'}")
        elif len(shape) != 3 or shape[0] != 3:
            problems.append(f"camera {key!r} has shape {list(shape)}; expected [3, H, W] (RGB)")
    for key in features(config, "ENV"):
        problems.append(f"environment-state feature {key!r}: rsim feeds no environment state")
    actions = features(config, "ACTION")
    if list(actions) != ["action"]:
        problems.append(f"action features {list(actions)}; expected one, 'action'")
    elif actions["action"] != (action_dim,):
        problems.append(f"action feature has shape {list(actions['action'])}; {embodiment}'s "
                        f"action groups have {action_dim} DoF")
    if problems:
        raise Refused("the checkpoint does not fit:\n  " + "\n  ".join(problems))
    return {"state_key": state_key, "state_dim": state_dim, "action_dim": action_dim}


# The state-dict prefixes of the normalisation modules lerobot kept inside its policies before
# 0.4 (lerobot's migrate_policy_normalization reads the same ones).
LEGACY_PREFIXES = ("normalize_inputs.", "normalize_targets.", "unnormalize_outputs.")


def legacy(checkpoint: pathlib.Path) -> bool:
    """Whether the checkpoint keeps its normalisation statistics inside model.safetensors (lerobot
    before 0.4) and has no processor files."""
    weights = checkpoint / "model.safetensors"
    if (checkpoint / "policy_preprocessor.json").is_file() or not weights.is_file():
        return False
    from safetensors import safe_open

    with safe_open(str(weights), "np") as f:
        return any(k.startswith(LEGACY_PREFIXES) for k in f.keys())


# Runs lerobot's migration as its command line does, except that the model card it writes last
# is not sent to the hub's YAML validator (no network here; the card does not affect the
# migrated files).
MIGRATE = """
import runpy, sys
import huggingface_hub.repocard
huggingface_hub.repocard.RepoCard.validate = lambda self, repo_type=None: None
sys.argv = ["migrate_policy_normalization", "--pretrained-path", sys.argv[1], "--output-dir", sys.argv[2]]
runpy.run_module("lerobot.processor.migrate_policy_normalization", run_name="__main__")
"""


def migrate(checkpoint: pathlib.Path, out: pathlib.Path) -> pathlib.Path:
    """A pre-0.4 checkpoint in lerobot 0.4's layout, by lerobot's own migration (its statistics
    moved into processor files), written to OUT."""
    p = subprocess.run([sys.executable, "-c", MIGRATE, str(checkpoint), str(out)],
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"lerobot's migrate_policy_normalization failed: {p.stdout}{p.stderr}")
    return out


def diffusion_problems(config_file: pathlib.Path, config: dict) -> list:
    """What of a Diffusion Policy's configuration rsim's sampler cannot do as lerobot does."""
    problems = []
    scheduler = config.get("noise_scheduler_type")
    if scheduler not in ("DDPM", "DDIM"):
        problems.append(f"{config_file}: noise_scheduler_type {scheduler!r}; expected DDPM or DDIM")
    if config.get("prediction_type") not in ("epsilon", "sample"):
        problems.append(f"{config_file}: prediction_type {config.get('prediction_type')!r}; "
                        "expected epsilon or sample")
    if config.get("beta_schedule") not in ("squaredcos_cap_v2", "linear", "scaled_linear"):
        problems.append(f"{config_file}: beta_schedule {config.get('beta_schedule')!r}; expected "
                        "squaredcos_cap_v2, linear or scaled_linear")
    if config.get("resize_shape") is not None:
        problems.append(f"{config_file}: resize_shape {config['resize_shape']}: lerobot's resize "
                        "step is not imported yet; expected none (a crop is supported)")
    steps = config.get("num_inference_steps")
    if scheduler == "DDPM" and steps not in (None, config.get("num_train_timesteps")):
        problems.append(f"{config_file}: num_inference_steps {steps} with DDPM; rsim's DDPM takes "
                        f"all {config.get('num_train_timesteps')} training steps (use DDIM to skip)")
    if config.get("n_action_steps", 0) > config.get("horizon", 0) - config.get("n_obs_steps", 1) + 1:
        problems.append(f"{config_file}: n_action_steps {config.get('n_action_steps')} > horizon - "
                        "n_obs_steps + 1")
    return problems


def chunk_size(config: dict) -> int:
    """The actions one call samples: ACT's chunk_size, Diffusion's horizon."""
    return config["horizon"] if config["type"] == "diffusion" else config["chunk_size"]


def load(checkpoint: pathlib.Path, policy_type: str):
    """lerobot's own policy and processor pipelines, as its inference loads them."""
    import torch
    from lerobot.policies.factory import make_pre_post_processors

    if policy_type == "diffusion":
        from lerobot.policies.diffusion.modeling_diffusion import DiffusionPolicy as Policy
    else:
        from lerobot.policies.act.modeling_act import ACTPolicy as Policy
    torch.set_grad_enabled(False)
    policy = Policy.from_pretrained(str(checkpoint))
    policy.eval()
    preprocessor, postprocessor = make_pre_post_processors(policy.config,
                                                           pretrained_path=str(checkpoint))
    return policy, preprocessor, postprocessor


def lerobot_chunk(policy, preprocessor, postprocessor, inputs: dict):
    """What lerobot computes for one call: pre-processor -> the chunk -> post-processor."""
    batch = preprocessor(dict(inputs))
    return postprocessor(policy.predict_action_chunk(batch))


def export(policy, preprocessor, postprocessor, keys: list, example: dict, out: pathlib.Path):
    """Traces lerobot's pipeline into ONNX (opset 17): inputs named as rsim feeds them, batch 1,
    every shape static (with a symbolic batch the exporter also leaves the chunk axis unnamed)."""
    import torch

    class Pipeline(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.policy = policy

        def forward(self, *tensors):
            return lerobot_chunk(self.policy, preprocessor, postprocessor,
                                 dict(zip(keys, tensors)))

    # The tracer warns about lerobot's Python loops over tensors: their counts are fixed by the
    # features (cameras, chunk), which the trace fixes too.
    warnings.filterwarnings("ignore", category=torch.jit.TracerWarning)
    # In eval mode: the exporter restores the wrapper's own mode afterwards, for every submodule.
    torch.onnx.export(Pipeline().eval(), tuple(example[k] for k in keys), str(out),
                      opset_version=17, input_names=keys, output_names=["action"], dynamo=False)


def random_inputs(keys: list, config: dict, seed: int) -> dict:
    import torch

    g = torch.Generator().manual_seed(seed)
    shapes = {**features(config, "STATE"), **features(config, "VISUAL")}
    inputs = {}
    for k in keys:
        if len(shapes[k]) == 3:
            inputs[k] = torch.rand((1, *shapes[k]), generator=g)  # RGB in [0, 1]
        else:
            inputs[k] = torch.randn((1, *shapes[k]), generator=g) * 0.5
    return inputs


def relative_error(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(float(np.max(np.abs(b))), 1e-12))


def verify(policy, preprocessor, postprocessor, keys, config, model: pathlib.Path, rsim: str,
           work: pathlib.Path, calls: int = 3) -> dict:
    """The exported model against lerobot on the same inputs: onnxruntime and rsim's executor."""
    import onnxruntime

    session = onnxruntime.InferenceSession(str(model), providers=["CPUExecutionProvider"])
    worst_ort = worst_rsim = 0.0
    for call in range(calls):
        inputs = random_inputs(keys, config, seed=100 + call)
        expected = lerobot_chunk(policy, preprocessor, postprocessor, inputs).numpy()
        feed = {k: v.numpy() for k, v in inputs.items()}
        worst_ort = max(worst_ort, relative_error(session.run(["action"], feed)[0], expected))
        args = [rsim, "policy", "run", str(model)]
        for k, v in feed.items():
            np.save(work / f"{k}.npy", v)
            args += ["--input", f"{k}={work / (k + '.npy')}"]
        args += ["--output", f"action={work / 'action.npy'}"]
        subprocess.run(args, check=True, capture_output=True, text=True)
        worst_rsim = max(worst_rsim, relative_error(np.load(work / "action.npy"), expected))
    return {"calls": calls, "max_relative_error_onnxruntime": worst_ort,
            "max_relative_error_rsim": worst_rsim}


def episode_check(policy, preprocessor, postprocessor, keys: list, config: dict, skill: pathlib.Path,
                  rsim: str, work: pathlib.Path, seed: int = 7) -> dict:
    """One episode's worth of observations through lerobot's select_action (its queue or its
    temporal ensembler, post-processed; a diffusion policy's with rsim's noise) and through
    `rsim replay` of the imported skill (rsim's chunk schedule): the largest relative difference
    over all steps."""
    import torch

    steps = 2 * chunk_size(config) + 5  # several chunk boundaries, a full ensemble window
    rng = np.random.default_rng(seed)
    state_key, image_keys = keys[0], keys[1:]
    state = rng.normal(0, 0.5, (steps, features(config, "STATE")[state_key][0])).astype(np.float32)
    images = {}
    for k in image_keys:
        _, h, w = features(config, "VISUAL")[k]
        images[k] = rng.integers(0, 256, (steps, h, w, 3), dtype=np.uint8)
    batches = []
    for t in range(steps):
        batch = {state_key: torch.from_numpy(state[t:t + 1])}
        for k in image_keys:
            batch[k] = torch.from_numpy(images[k][t]).permute(2, 0, 1)[None].float() / 255
        batches.append(batch)
    if config["type"] == "diffusion":
        import lerobot_diffusion  # torch and diffusers: loaded only once the checkpoint fits

        expected = lerobot_diffusion.lerobot_episode(policy, preprocessor, postprocessor, batches)
    else:
        policy.reset()
        expected = np.stack([postprocessor(policy.select_action(preprocessor(b))).numpy()[0]
                             for b in batches])
    np.save(work / "episode_state.npy", state)
    args = [rsim, "replay", "--skill", str(skill), "--state", str(work / "episode_state.npy"),
            "--out", str(work / "episode_actions.npy")]
    for k in image_keys:
        np.save(work / f"episode_{k}.npy", images[k])
        args += ["--image", f"{k}={work / f'episode_{k}.npy'}"]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"rsim replay failed: {p.stdout}{p.stderr}")
    actual = np.load(work / "episode_actions.npy")
    return {"steps": steps, "max_relative_error": relative_error(actual, expected)}


def call_latency_ms(rsim: str, model: pathlib.Path, work: pathlib.Path, keys: list,
                    output: str = "action") -> float:
    """rsim's median time per call of the exported model on this machine (inputs from verify)."""
    args = [rsim, "policy", "run", str(model), "--repeat", "6"]
    for k in keys:
        args += ["--input", f"{k}={work / (k + '.npy')}"]
    args += ["--output", f"{output}={work / ('latency_' + output + '.npy')}"]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    match = re.search(r"median ([0-9.]+) ms", out)
    if not match:
        raise RuntimeError(f"rsim policy run --repeat printed no median: {out}")
    return float(match.group(1))


def manifest(config: dict, fit: dict, embodiment: str, name: str, license_: str,
             checkpoint: pathlib.Path, actions: list, latency_ms: float) -> str:
    """The rSkill manifest of the imported checkpoint: its features, chunking and runtime."""
    cameras = features(config, "VISUAL")
    inside = ("encoder.onnx and denoiser.onnx's metadata" if config["type"] == "diffusion"
              else "model.onnx")
    lines = [
        f"# Imported from the lerobot {config['type']} checkpoint {checkpoint.name} by",
        "# policies/export/import_lerobot.py: lerobot's normalisation and unnormalisation are inside",
        f"# {inside}. provenance.json beside this file has the checkpoint's file hashes and the",
        "# conversion's check against lerobot's own inference.",
        'schema_version: "0.1"',
        f"name: {name}",
        "version: 0.1.0",
        f"license: {license_}",
        "role: s1",
        "kind: vla",
        f"model_family: {config['type']}",
        f"embodiment_tags: [{embodiment}]",
        "sensors_required:",
    ]
    for key, (_, height, width) in cameras.items():
        lines += ["  - modality: rgb", f"    vla_feature_key: {key}",
                  f"    min_width: {width}", f"    min_height: {height}"]
    lines += [
        f"# n_dof ({fit['action_dim']}) and vla_action_key are filled from {embodiment}'s action group.",
        "actuators_required:",
        "  - kind: joint_position",
        "    control_mode_semantics:",
        "      mode: absolute",
        "runtime: onnx",
        "quantization:",
        "  dtype: fp32",
        "  backend: onnx",
    ]
    diffusion = config["type"] == "diffusion"
    if diffusion:
        lines += [
            "# lerobot's U-Net; its metadata holds the noise scheduler, the unnormalisation and the",
            f"# observation history ({config['n_obs_steps']} steps; docs/onnx.md).",
            "weights_uri: local://denoiser.onnx",
            "policy_extras:",
            "  observation_encoder: encoder.onnx",
            f"# The horizon; execution starts at row n_obs_steps - 1 ({config['n_obs_steps'] - 1}).",
        ]
    else:
        lines.append("weights_uri: local://model.onnx")
    lines += [
        f"chunk_size: {chunk_size(config)}",
        f"# Four times rsim's median call on the importing machine ({latency_ms:.1f} ms); edit it for",
        "# the machine that evaluates.",
        "latency_budget:",
        f"  per_chunk_ms: {max(5, 5 * math.ceil(4 * latency_ms / 5))}",
    ]
    if not diffusion and config.get("temporal_ensemble_coeff") is not None:
        lines += ["# lerobot re-infers every step and blends the overlapping chunks.",
                  "policy_extras:",
                  f"  temporal_ensemble_coeff: {config['temporal_ensemble_coeff']}"]
    else:
        lines.append(f"n_action_steps: {config['n_action_steps']}")
    lines += [
        "description: >-",
        f"  A lerobot {config['type'].upper()} policy imported from its checkpoint: "
        + ", ".join(f"{k} at {w}x{h}" for k, (_, h, w) in cameras.items())
        + f" and the {fit['state_dim']}-D state in, chunks of {chunk_size(config)} "
        f"{fit['action_dim']}-D actions out.",
        f"actions: [{', '.join(actions)}]",
        f"state_contract:\n  dim: {fit['state_dim']}",
        f"action_contract:\n  dim: {fit['action_dim']}\n  representation: joint_positions",
        "benchmarks: {}",
    ]
    return "\n".join(lines) + "\n"


def export_and_verify(policy, preprocessor, postprocessor, keys: list, config: dict, fit: dict,
                      args, work: pathlib.Path):
    """The exported models in WORK, their check against lerobot on the same inputs and rsim's
    median call time; None (after saying why) when a check differs by more than --tolerance."""
    if config["type"] == "diffusion":
        import lerobot_diffusion  # torch and diffusers: loaded only once the checkpoint fits

        encoder, denoiser = lerobot_diffusion.export(
            policy, preprocessor, postprocessor, keys, random_inputs(keys, config, 0),
            fit["action_dim"], work)
        check = lerobot_diffusion.verify(
            policy, preprocessor, keys, lambda seed: random_inputs(keys, config, seed), encoder,
            denoiser, args.rsim, work)
        print(f"import_lerobot: against lerobot's own modules over {check['calls']} calls: max "
              f"relative error, encoder {check['max_relative_error_encoder_onnxruntime']:.2e} "
              f"(onnxruntime) {check['max_relative_error_encoder_rsim']:.2e} (rsim), denoiser "
              f"{check['max_relative_error_denoiser_onnxruntime']:.2e} (onnxruntime) "
              f"{check['max_relative_error_denoiser_rsim']:.2e} (rsim)")
        models = [encoder, denoiser]
        # One call: the encoder, then the denoiser at every inference step.
        latency_ms = (call_latency_ms(args.rsim, encoder, work, keys, "global_cond")
                      + policy.diffusion.num_inference_steps * call_latency_ms(
                          args.rsim, denoiser, work, ["noisy_action", "timestep", "global_cond"],
                          "prediction"))
    else:
        model = work / "model.onnx"
        export(policy, preprocessor, postprocessor, keys, random_inputs(keys, config, 0), model)
        check = verify(policy, preprocessor, postprocessor, keys, config, model, args.rsim, work)
        print(f"import_lerobot: against lerobot's own inference over {check['calls']} calls: max "
              f"relative error {check['max_relative_error_onnxruntime']:.2e} (onnxruntime), "
              f"{check['max_relative_error_rsim']:.2e} (rsim)")
        models = [model]
        latency_ms = call_latency_ms(args.rsim, model, work, keys)
    worst = max(v for k, v in check.items() if k.startswith("max_relative_error"))
    if worst > args.tolerance:
        print(f"import_lerobot: the export differs from lerobot by {worst:.2e} > "
              f"{args.tolerance:.0e}; nothing written", file=sys.stderr)
        return None
    return models, check, latency_ms


def run_rsim(rsim: str, args: list) -> tuple[int, str]:
    p = subprocess.run([rsim, *args], capture_output=True, text=True)
    return p.returncode, (p.stdout + p.stderr).strip()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("checkpoint", type=pathlib.Path)
    parser.add_argument("--embodiment", required=True)
    parser.add_argument("--out", type=pathlib.Path, required=True)
    parser.add_argument("--name", help="manifest name (default: lerobot/<out folder name>)")
    parser.add_argument("--license", default="apache-2.0")
    parser.add_argument("--actions", default="generalist",
                        help="the manifest's actions, comma-separated, from the manifest schema's "
                             "list (default: generalist; a checkpoint does not say what it does)")
    parser.add_argument("--rsim", default=str(ROOT / "build" / "eval" / "rsim"))
    parser.add_argument("--tolerance", type=float, default=1e-4,
                        help="largest relative error against lerobot accepted")
    args = parser.parse_args()

    try:
        config_file = args.checkpoint / "config.json"
        if not config_file.is_file():
            raise Refused(f"{args.checkpoint}: no config.json; expected a folder lerobot's "
                          "save_pretrained wrote")
        config = json.loads(config_file.read_text())
        fit = check_fit(args.checkpoint, config, args.embodiment)
        if args.out.exists() and any(args.out.iterdir()):
            raise Refused(f"--out {args.out}: the folder is not empty; expected a new folder")
    except Refused as e:
        print(f"import_lerobot: refused, nothing written: {e}", file=sys.stderr)
        return 2

    keys = [fit["state_key"], *features(config, "VISUAL")]
    with tempfile.TemporaryDirectory() as scratch:
        work = pathlib.Path(scratch)
        source = args.checkpoint
        if legacy(args.checkpoint):
            source = migrate(args.checkpoint, work / "migrated")
            print("import_lerobot: a checkpoint from before lerobot 0.4 (normalisation inside "
                  "model.safetensors): migrated with lerobot's migrate_policy_normalization")
        policy, preprocessor, postprocessor = load(source, config["type"])
        exported = export_and_verify(policy, preprocessor, postprocessor, keys, config, fit, args,
                                     work)
        if exported is None:
            return 1
        models, check, latency_ms = exported
        # The skill is staged in the scratch folder: the episode check replays it there, and a
        # failed check leaves nothing in --out.
        stage = work / "skill"
        stage.mkdir()
        for model in models:
            shutil.copy(model, stage / model.name)
        name = args.name or f"lerobot/{args.out.name}"
        (stage / "rskill.yaml").write_text(
            manifest(config, fit, args.embodiment, name, args.license, args.checkpoint,
                     args.actions.split(","), latency_ms))
        episode = episode_check(policy, preprocessor, postprocessor, keys, config, stage,
                                args.rsim, work)
        check["episode"] = episode
        print(f"import_lerobot: one episode ({episode['steps']} steps) of lerobot's select_action "
              f"against rsim replay: max relative error {episode['max_relative_error']:.2e}")
        if episode["max_relative_error"] > args.tolerance:
            print(f"import_lerobot: the episode differs from lerobot by "
                  f"{episode['max_relative_error']:.2e} > {args.tolerance:.0e}; nothing written",
                  file=sys.stderr)
            return 1
        from importlib.metadata import version
        (stage / "provenance.json").write_text(json.dumps({
            "source": "lerobot checkpoint",
            "checkpoint": str(args.checkpoint),
            "checkpoint_sha256": {p.name: sha256(p) for p in sorted(args.checkpoint.iterdir())
                                  if p.is_file()},
            "lerobot_version": version("lerobot"),
            "torch_version": version("torch"),
            "policy_type": config["type"],
            "migrated_from_pre_0_4": source != args.checkpoint,
            "check_against_lerobot": check,
            "command": " ".join(sys.argv),
        }, indent=2) + "\n")
        args.out.mkdir(parents=True, exist_ok=True)
        written = [m.name for m in models] + ["rskill.yaml", "provenance.json"]
        for f in written:
            shutil.copy(stage / f, args.out / f)
    print(f"import_lerobot: wrote {args.out}/" + ", ".join(sorted(written)))

    verdict = 0
    for label, command in (("rsim validate", ["validate", str(args.out / "rskill.yaml")]),
                           ("rsim check", ["check", "--skill", str(args.out)])):
        code, output = run_rsim(args.rsim, command)
        print(f"{label}: {'ok' if code == 0 else f'exit {code}'}")
        if code != 0:
            print(output)
            verdict = code
    return verdict


if __name__ == "__main__":
    sys.exit(main())
