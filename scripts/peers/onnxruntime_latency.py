"""ONNX Runtime's side of `rsim bench`'s onnx_vs_onnxruntime: the latency of one model call.

    python scripts/peers/onnxruntime_latency.py MODEL.onnx --input NAME=FILE.npy ... \
        --calls 50 --threads 1

Runs the model as users run it (a CPU InferenceSession, default graph optimisations) with the
intra- and inter-op thread counts fixed to --threads, warms it up, then times --calls calls one
by one. Prints one JSON object: onnxruntime's version, the thread count, each call's ms, and the
process's peak resident memory (MiB, getrusage) before the session is made, after it is made
(the model loaded) and after the calls.
"""

import argparse
import json
import resource
import time

import numpy as np
import onnxruntime


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model")
    parser.add_argument("--input", action="append", default=[], metavar="NAME=FILE.npy")
    parser.add_argument("--calls", type=int, default=50)
    parser.add_argument("--warmup", type=int, default=5)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()

    def peak_mib():  # ru_maxrss is in KiB on Linux
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0

    feeds = {}
    for item in args.input:
        name, _, path = item.partition("=")
        feeds[name] = np.load(path)
    rss = {"before_load": peak_mib()}
    options = onnxruntime.SessionOptions()
    options.intra_op_num_threads = args.threads
    options.inter_op_num_threads = args.threads
    options.execution_mode = onnxruntime.ExecutionMode.ORT_SEQUENTIAL
    session = onnxruntime.InferenceSession(args.model, options, providers=["CPUExecutionProvider"])
    rss["after_load"] = peak_mib()
    for _ in range(args.warmup):
        session.run(None, feeds)
    ms = []
    for _ in range(args.calls):
        start = time.perf_counter()
        session.run(None, feeds)
        ms.append(1000.0 * (time.perf_counter() - start))
    rss["after_calls"] = peak_mib()
    print(json.dumps({"onnxruntime": onnxruntime.__version__, "threads": args.threads, "ms": ms,
                      "peak_rss_mib": rss}))


if __name__ == "__main__":
    main()
