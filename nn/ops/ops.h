#pragma once

// The kernel factories of nn/ops/*.cc, one per op, grouped by file. Each is registered by one
// line in nn/ops/registry.cc. A factory throws UnsupportedError for a node it does not implement.

#include <memory>

#include "nn/kernel.h"

namespace rsim::nn::ops {

// nn/ops/elementwise.cc
std::unique_ptr<Kernel> CreateAbs(const NodeInfo& node);
std::unique_ptr<Kernel> CreateAdd(const NodeInfo& node);
std::unique_ptr<Kernel> CreateAnd(const NodeInfo& node);
std::unique_ptr<Kernel> CreateCast(const NodeInfo& node);
std::unique_ptr<Kernel> CreateCeil(const NodeInfo& node);
std::unique_ptr<Kernel> CreateClip(const NodeInfo& node);
std::unique_ptr<Kernel> CreateCos(const NodeInfo& node);
std::unique_ptr<Kernel> CreateDiv(const NodeInfo& node);
std::unique_ptr<Kernel> CreateElu(const NodeInfo& node);
std::unique_ptr<Kernel> CreateEqual(const NodeInfo& node);
std::unique_ptr<Kernel> CreateErf(const NodeInfo& node);
std::unique_ptr<Kernel> CreateExp(const NodeInfo& node);
std::unique_ptr<Kernel> CreateFloor(const NodeInfo& node);
std::unique_ptr<Kernel> CreateGreater(const NodeInfo& node);
std::unique_ptr<Kernel> CreateGreaterOrEqual(const NodeInfo& node);
std::unique_ptr<Kernel> CreateHardSigmoid(const NodeInfo& node);
std::unique_ptr<Kernel> CreateHardSwish(const NodeInfo& node);
std::unique_ptr<Kernel> CreateLeakyRelu(const NodeInfo& node);
std::unique_ptr<Kernel> CreateLess(const NodeInfo& node);
std::unique_ptr<Kernel> CreateLessOrEqual(const NodeInfo& node);
std::unique_ptr<Kernel> CreateLog(const NodeInfo& node);
std::unique_ptr<Kernel> CreateMax(const NodeInfo& node);
std::unique_ptr<Kernel> CreateMean(const NodeInfo& node);
std::unique_ptr<Kernel> CreateMin(const NodeInfo& node);
std::unique_ptr<Kernel> CreateMod(const NodeInfo& node);
std::unique_ptr<Kernel> CreateMul(const NodeInfo& node);
std::unique_ptr<Kernel> CreateNeg(const NodeInfo& node);
std::unique_ptr<Kernel> CreateNot(const NodeInfo& node);
std::unique_ptr<Kernel> CreateOr(const NodeInfo& node);
std::unique_ptr<Kernel> CreatePRelu(const NodeInfo& node);
std::unique_ptr<Kernel> CreatePow(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReciprocal(const NodeInfo& node);
std::unique_ptr<Kernel> CreateRelu(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSelu(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSigmoid(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSign(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSin(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSoftplus(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSoftsign(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSqrt(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSub(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSum(const NodeInfo& node);
std::unique_ptr<Kernel> CreateTanh(const NodeInfo& node);
std::unique_ptr<Kernel> CreateWhere(const NodeInfo& node);
std::unique_ptr<Kernel> CreateXor(const NodeInfo& node);

// nn/ops/linalg.cc
std::unique_ptr<Kernel> CreateGemm(const NodeInfo& node);
std::unique_ptr<Kernel> CreateMatMul(const NodeInfo& node);

// nn/ops/normalization.cc
std::unique_ptr<Kernel> CreateLayerNormalization(const NodeInfo& node);
std::unique_ptr<Kernel> CreateLogSoftmax(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSoftmax(const NodeInfo& node);

// nn/ops/reduce.cc
std::unique_ptr<Kernel> CreateArgMax(const NodeInfo& node);
std::unique_ptr<Kernel> CreateArgMin(const NodeInfo& node);
std::unique_ptr<Kernel> CreateCumSum(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReduceL1(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReduceL2(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReduceLogSum(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReduceLogSumExp(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReduceMax(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReduceMean(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReduceMin(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReduceProd(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReduceSum(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReduceSumSquare(const NodeInfo& node);

// nn/ops/shape.cc
std::unique_ptr<Kernel> CreateConcat(const NodeInfo& node);
std::unique_ptr<Kernel> CreateConstant(const NodeInfo& node);
std::unique_ptr<Kernel> CreateConstantOfShape(const NodeInfo& node);
std::unique_ptr<Kernel> CreateDropout(const NodeInfo& node);
std::unique_ptr<Kernel> CreateExpand(const NodeInfo& node);
std::unique_ptr<Kernel> CreateFlatten(const NodeInfo& node);
std::unique_ptr<Kernel> CreateGather(const NodeInfo& node);
std::unique_ptr<Kernel> CreateGatherElements(const NodeInfo& node);
std::unique_ptr<Kernel> CreateIdentity(const NodeInfo& node);
std::unique_ptr<Kernel> CreateRange(const NodeInfo& node);
std::unique_ptr<Kernel> CreateReshape(const NodeInfo& node);
std::unique_ptr<Kernel> CreateShape(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSize(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSlice(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSplit(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSqueeze(const NodeInfo& node);
std::unique_ptr<Kernel> CreateTile(const NodeInfo& node);
std::unique_ptr<Kernel> CreateTranspose(const NodeInfo& node);
std::unique_ptr<Kernel> CreateUnsqueeze(const NodeInfo& node);

// nn/ops/batch_norm.cc
std::unique_ptr<Kernel> CreateBatchNormalization(const NodeInfo& node);
std::unique_ptr<Kernel> CreateInstanceNormalization(const NodeInfo& node);
std::unique_ptr<Kernel> CreateLpNormalization(const NodeInfo& node);

// nn/ops/conv.cc
std::unique_ptr<Kernel> CreateConv(const NodeInfo& node);
std::unique_ptr<Kernel> CreateConvTranspose(const NodeInfo& node);

// nn/ops/pool.cc
std::unique_ptr<Kernel> CreateAveragePool(const NodeInfo& node);
std::unique_ptr<Kernel> CreateGlobalAveragePool(const NodeInfo& node);
std::unique_ptr<Kernel> CreateGlobalMaxPool(const NodeInfo& node);
std::unique_ptr<Kernel> CreateMaxPool(const NodeInfo& node);

// nn/ops/resize.cc
std::unique_ptr<Kernel> CreateResize(const NodeInfo& node);

// nn/ops/spatial.cc
std::unique_ptr<Kernel> CreateDepthToSpace(const NodeInfo& node);
std::unique_ptr<Kernel> CreatePad(const NodeInfo& node);
std::unique_ptr<Kernel> CreateSpaceToDepth(const NodeInfo& node);

}  // namespace rsim::nn::ops
