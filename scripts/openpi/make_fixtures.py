"""Writes the msgpack-numpy fixtures rsim's decoder and encoder are tested against, with
openpi-client's own codec (openpi_client.msgpack_numpy.packb), so the bytes are what an openpi
server sends and what its client sends. Regenerate with:

    bash scripts/openpi/setup_venv.sh
    .venv-openpi/bin/python scripts/openpi/make_fixtures.py tests/testdata/openpi

Each fixture is NAME.msgpack; MANIFEST.txt lists them with what rsim must decode from them.
"""

import pathlib
import sys

import numpy as np
from openpi_client import msgpack_numpy


def fixtures():
    chunk = (np.arange(50 * 14, dtype=np.float32).reshape(50, 14) / 7.0 - 3.0).astype(np.float32)
    yield "aloha_reply", {
        "actions": chunk,
        "policy_timing": {"infer_ms": 12.5},
        "server_timing": {"infer_ms": 13.0, "prev_total_ms": 20.25},
    }, "actions float32[50, 14] = arange(700) / 7 - 3; policy_timing.infer_ms 12.5"
    yield "libero_reply_f64", {"actions": np.linspace(-1.0, 1.0, 10 * 7).reshape(10, 7)}, \
        "actions float64[10, 7] = linspace(-1, 1, 70)"
    yield "metadata_empty", {}, "an empty map"
    yield "metadata_reset_pose", {"reset_pose": np.array([0.0, -0.96, 1.16, 0.0, -0.3, 0.0],
                                                         dtype=np.float64)}, \
        "reset_pose float64[6] = 0, -0.96, 1.16, 0, -0.3, 0"
    image = (np.arange(3 * 4 * 5) % 256).astype(np.uint8).reshape(3, 4, 5)
    yield "aloha_observation", {
        "state": np.arange(14, dtype=np.float64) * 0.5,
        "images": {"cam_high": image},
        "prompt": "transfer the cube",
    }, "state float64[14] = 0.5 i; images.cam_high uint8[3, 4, 5] = i % 256; prompt str"
    yield "scalars", {"count": np.int64(7), "gain": np.float32(0.25), "flag": np.bool_(True),
                      "mask": np.array([True, False, True])}, \
        "npgeneric int64 7, float32 0.25, bool true; mask bool[3]"
    yield "strings_array", {"actions": np.array(["ab", "cd"])}, \
        "actions <U2[2]: a dtype rsim refuses as an action"
    yield "str_key_ndarray", {"actions": {"__ndarray__": True, "data": b"\x00" * 4,
                                          "dtype": "<f4", "shape": [1]}}, \
        "str keys: not an ndarray to msgpack-numpy, so a plain map"


def main(out_dir):
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    lines = ["# Written by scripts/openpi/make_fixtures.py with openpi-client's msgpack_numpy.packb"]
    for name, value, what in fixtures():
        data = msgpack_numpy.packb(value)
        (out / f"{name}.msgpack").write_bytes(data)
        # The fixture must survive openpi's own decoder, as a server's peer would read it.
        msgpack_numpy.unpackb(data)
        lines.append(f"{name}.msgpack: {what}")
    (out / "MANIFEST.txt").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "tests/testdata/openpi")
