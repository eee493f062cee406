#pragma once

// The executor's behavioural fingerprint: a hash of the outputs of one fixed probe network run by
// the active kernel path. It changes when the executor computes other bits (a new kernel, a
// fusion that reorders a sum, another kernel path) and not when code around it changes, so a
// record that names it says whether today's build can replay it exactly.

#include <string>

namespace rsim::nn {

// 16 hex digits. The probe (nn/executor_fingerprint.cc) is a small graph of the ops rsim's
// policies use, on the paths their shapes take: 3x3, strided and pointwise Conv with fused Relu,
// MaxPool, BatchNormalization, residual Add, MatMul on constant weights wide and narrow and on two
// activations, LayerNormalization, Softmax, Gemm, and the elementwise functions of diffusion
// embeddings. Inputs and weights come from integer arithmetic, not libm. Computed on each call
// (about a millisecond); throws rsim::Error only if the executor cannot run its own probe, which
// is a bug.
std::string ExecutorFingerprint();

}  // namespace rsim::nn
