"""A policy server built the way openpi's WebsocketPolicyServer is (openpi
src/openpi/serving/websocket_policy_server.py), on openpi-client's msgpack_numpy codec and the
websockets library: metadata frame first, then one observation in, one action map out, a text
frame with the traceback on an error. It serves one of two tiny policies, so rsim's client can be
tested against the real codec without a GPU:

    hold       actions [1, 14]: the connection's first observed `state`, as rsim's `hold` answers
    wrong_dim  actions [10, 7]: a LIBERO-sized chunk, which rsim must refuse for ALOHA

Listens on 127.0.0.1 only; prints "port N" once it accepts. Run with the venv of
scripts/openpi/setup_venv.sh:  .venv-openpi/bin/python scripts/openpi/serve.py --policy hold
"""

import argparse
import sys
import traceback

import numpy as np
import websockets.sync.server
from openpi_client import msgpack_numpy


def handler_for(policy):
    def handle(connection):
        packer = msgpack_numpy.Packer()
        connection.send(packer.pack({}))
        first_state = None
        while True:
            try:
                obs = msgpack_numpy.unpackb(connection.recv())
                if first_state is None:
                    first_state = np.asarray(obs["state"], dtype=np.float64).copy()
                if policy == "hold":
                    actions = first_state.reshape(1, -1)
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
    parser.add_argument("--policy", choices=["hold", "wrong_dim"], default="hold")
    parser.add_argument("--port", type=int, default=0)
    args = parser.parse_args()
    with websockets.sync.server.serve(handler_for(args.policy), "127.0.0.1", args.port,
                                      compression=None, max_size=None) as server:
        print(f"port {server.socket.getsockname()[1]}", flush=True)
        server.serve_forever()


if __name__ == "__main__":
    sys.exit(main())
