"""A policy server built the way openpi's WebsocketPolicyServer is (openpi
src/openpi/serving/websocket_policy_server.py), on openpi-client's msgpack_numpy codec and the
websockets library: metadata frame first, then one observation in, one action map out, a text
frame with the traceback on an error. It serves one of three policies, so rsim's client can be
tested against the real codec without a GPU:

    hold       actions [1, 14]: the connection's first observed `state`, as rsim's `hold` answers
    wrong_dim  actions [10, 7]: a LIBERO-sized chunk, which rsim must refuse for ALOHA
    onnx       --model M.onnx run by onnxruntime (one thread) on rsim's `rsim` mapping: the frames
               as rendered and the state, turned into the model's inputs as rsim's in-process
               ONNX policy turns them (docs/onnx.md); the reply is the model's chunk

For the equivalence check (scripts/openpi/equivalence.sh): the same export, served by onnxruntime
and run in-process by rsim's executor, over one suite's seeds.

Listens on 127.0.0.1 only; prints "port N" once it accepts. Run with the venv of
scripts/openpi/setup_venv.sh:  .venv-openpi/bin/python scripts/openpi/serve.py --policy hold
"""

import argparse
import sys
import traceback

import numpy as np
import websockets.sync.server
from openpi_client import msgpack_numpy


class OnnxPolicy:
    """rsim's ONNX I/O contract over onnxruntime: observation.state float32 [1, n] and each
    observation.images.<camera> float32 [1, 3, H, W] in [0, 1], from the `rsim` mapping's keys
    (the feature key with '/' for '.'); the output `action` [1, chunk, dim]."""

    def __init__(self, model):
        import onnxruntime

        options = onnxruntime.SessionOptions()
        options.intra_op_num_threads = 1
        options.inter_op_num_threads = 1
        self.session = onnxruntime.InferenceSession(model, options,
                                                    providers=["CPUExecutionProvider"])
        # rsim scales by the float32 quotient 1/255, not by a division per pixel
        self.scale = np.float32(1) / np.float32(255)

    def __call__(self, obs):
        feeds = {}
        for spec in self.session.get_inputs():
            key = spec.name.replace(".", "/")
            if key not in obs:
                raise KeyError(f"the observation has no '{key}' for input {spec.name}; "
                               f"it has {sorted(obs)}")
            value = np.asarray(obs[key])
            if value.dtype == np.uint8:  # HWC frame -> [1, 3, H, W]
                value = (value.astype(np.float32) * self.scale).transpose(2, 0, 1)
            feeds[spec.name] = value.astype(np.float32)[np.newaxis]
        (action,) = self.session.run(["action"], feeds)
        return action[0]


def handler_for(policy, model):
    def handle(connection):
        packer = msgpack_numpy.Packer()
        connection.send(packer.pack({}))
        first_state = None
        while True:
            try:
                obs = msgpack_numpy.unpackb(connection.recv())
                if policy == "hold" and first_state is None:
                    first_state = np.asarray(obs["state"], dtype=np.float64).copy()
                if policy == "hold":
                    actions = first_state.reshape(1, -1)
                elif policy == "onnx":
                    actions = model(obs)
                else:
                    actions = np.zeros((10, 7), dtype=np.float32)
                connection.send(packer.pack({"actions": actions,
                                             "policy_timing": {"infer_ms": 0.0}}))
            except websockets.ConnectionClosed:
                return
            except Exception:
                connection.send(traceback.format_exc())
                connection.close(code=1011, reason="Internal server error")
                return
    return handle


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--policy", choices=["hold", "wrong_dim", "onnx"], default="hold")
    parser.add_argument("--model", help="the ONNX export, for --policy onnx")
    parser.add_argument("--port", type=int, default=0)
    args = parser.parse_args()
    if (args.policy == "onnx") != (args.model is not None):
        parser.error("--model goes with --policy onnx, and only with it")
    model = OnnxPolicy(args.model) if args.model else None
    with websockets.sync.server.serve(handler_for(args.policy, model), "127.0.0.1", args.port,
                                      compression=None, max_size=None) as server:
        print(f"port {server.socket.getsockname()[1]}", flush=True)
        server.serve_forever()


if __name__ == "__main__":
    sys.exit(main())
