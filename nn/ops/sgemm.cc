#include "nn/ops/sgemm.h"

#include <algorithm>
#include <array>
#include <utility>

#include "nn/kernel_path.h"
#include "nn/ops/vector_math.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define RSIM_SGEMM_AVX2 1
#endif

namespace rsim::nn::ops {
namespace {

// The register tiles: with AVX2, 6 rows of A by 16 columns of B (12 accumulators of 8 floats);
// with AVX-512, 8 rows by 32 columns (16 accumulators of 16 floats).
constexpr std::int64_t kRows = 6;
constexpr std::int64_t kCols = 16;
constexpr std::int64_t kRows512 = 8;
// The rows of k in one block of a deep product (PackedSgemm::MultiplyBlocked).
constexpr std::int64_t kBlockDepth512 = 512;
constexpr std::int64_t kCols512 = 32;
// ChannelTiledConv's tile (positions by vectors of 16 channels), the channels of one group, the
// rows of k in one block (the group's weight block, 256 KiB, stays in L2 from tile to tile) and
// the output positions in one band of raw sums (256 KiB of scratch).
constexpr std::int64_t kChannelGroup = 64;
constexpr std::int64_t kChannelDepth = 1024;
constexpr std::int64_t kChannelBand = 1024;
constexpr std::int64_t kChannelPrefetch = 32;  // floats ahead of a tile's first position
// The bytes of RightPackedSgemm's B that one pass over A's row panels reads (half of a 1 MiB L2).
constexpr std::int64_t kRightBlockBytes = 256 * 1024;

bool HasAvx512() {
#ifdef RSIM_SGEMM_AVX2
  return ActiveKernelPath() == KernelPath::kAvx512;
#else
  return false;
#endif
}

#ifdef RSIM_SGEMM_AVX2
// `e` moved to the tile whose first element is C's (i0, j0): a tile's epilogue reads its row
// vectors from the tile's first row, column_bias from its first column, the addend from its
// first element.
Epilogue AtTile(const Epilogue& e, std::int64_t i0, std::int64_t j0) {
  Epilogue t = e;
  if (t.row_bias != nullptr) t.row_bias += i0;
  if (t.column_bias != nullptr) t.column_bias += j0;
  if (t.row_scale != nullptr) t.row_scale += i0;
  if (t.row_shift != nullptr) t.row_shift += i0;
  if (t.addend != nullptr) t.addend += i0 * t.addend_ld + j0;
  return t;
}

// Stores a tile kept in `tile` (rows of `stride` floats) into C with the epilogue, for the
// partial tiles of the AVX2 and AVX-512 paths. The row bias is added as 0 where there is none,
// as these kernels always have (-0 becomes +0: a record's bits depend on it). ReLU as the Relu
// op computes it: NaN stays NaN.
void StoreTile(const float* tile, std::int64_t stride, const Epilogue& e, float* c,
               std::int64_t ldc, std::int64_t rows, std::int64_t cols) {
  for (std::int64_t i = 0; i < rows; ++i) {
    const float add = e.row_bias == nullptr ? 0.0f : e.row_bias[i];
    float* row = c + i * ldc;
    const float* addend = e.addend == nullptr ? nullptr : e.addend + i * e.addend_ld;
    for (std::int64_t j = 0; j < cols; ++j) {
      float v = tile[i * stride + j] + add;
      if (e.column_bias != nullptr) v += e.column_bias[j];
      if (e.row_scale != nullptr) v *= e.row_scale[i];
      if (e.row_shift != nullptr) v += e.row_shift[i];
      if (addend != nullptr) v = e.addend_first ? addend[j] + v : v + addend[j];
      row[j] = e.relu && v < 0.0f ? 0.0f : v;
    }
  }
}

// StoreTile for a full AVX2 tile (16 columns): the same steps in the same order on 8 lanes at a
// time, so the same bits. Scalar, the fused batch norm, residual and ReLU of lerobot's ResNet
// made its convolutions about 10 % slower than the separate ops on this path.
__attribute__((target("avx2,fma"))) void StoreFullTileAvx2(const float* tile, const Epilogue& e,
                                                           float* c, std::int64_t ldc,
                                                           std::int64_t rows) {
  const __m256 zero = _mm256_setzero_ps();
  for (std::int64_t i = 0; i < rows; ++i) {
    const __m256 add = _mm256_set1_ps(e.row_bias == nullptr ? 0.0f : e.row_bias[i]);
    __m256 v0 = _mm256_add_ps(_mm256_loadu_ps(tile + i * kCols), add);
    __m256 v1 = _mm256_add_ps(_mm256_loadu_ps(tile + i * kCols + 8), add);
    if (e.column_bias != nullptr) {
      v0 = _mm256_add_ps(v0, _mm256_loadu_ps(e.column_bias));
      v1 = _mm256_add_ps(v1, _mm256_loadu_ps(e.column_bias + 8));
    }
    if (e.row_scale != nullptr) {
      const __m256 scale = _mm256_set1_ps(e.row_scale[i]);
      v0 = _mm256_mul_ps(v0, scale);
      v1 = _mm256_mul_ps(v1, scale);
    }
    if (e.row_shift != nullptr) {
      const __m256 shift = _mm256_set1_ps(e.row_shift[i]);
      v0 = _mm256_add_ps(v0, shift);
      v1 = _mm256_add_ps(v1, shift);
    }
    if (e.addend != nullptr) {
      const float* addend = e.addend + i * e.addend_ld;
      const __m256 a0 = _mm256_loadu_ps(addend), a1 = _mm256_loadu_ps(addend + 8);
      v0 = e.addend_first ? _mm256_add_ps(a0, v0) : _mm256_add_ps(v0, a0);
      v1 = e.addend_first ? _mm256_add_ps(a1, v1) : _mm256_add_ps(v1, a1);
    }
    if (e.relu) {  // max(0, v) returns v when v is NaN or -0, as the Relu op does
      v0 = _mm256_max_ps(zero, v0);
      v1 = _mm256_max_ps(zero, v1);
    }
    _mm256_storeu_ps(c + i * ldc, v0);
    _mm256_storeu_ps(c + i * ldc + 8, v1);
  }
  _mm256_zeroupper();  // the caller's callers run SSE code (see Tile)
}

// C tile [rows, cols] = A [6 rows][k] * B strip [k][16] with the epilogue, rows <= 6, cols <= 16.
// Row i of A is a[i][0], a[i][step], ...: a packed panel (step 6) or a row-major matrix (step 1).
__attribute__((target("avx2,fma"))) void Tile(const float* const* a_rows, std::int64_t step,
                                              const float* b, std::int64_t k, const Epilogue& e,
                                              float* c, std::int64_t ldc, std::int64_t rows,
                                              std::int64_t cols) {
  const float *a0 = a_rows[0], *a1 = a_rows[1], *a2 = a_rows[2];
  const float *a3 = a_rows[3], *a4 = a_rows[4], *a5 = a_rows[5];
  __m256 c00 = _mm256_setzero_ps(), c01 = _mm256_setzero_ps();
  __m256 c10 = _mm256_setzero_ps(), c11 = _mm256_setzero_ps();
  __m256 c20 = _mm256_setzero_ps(), c21 = _mm256_setzero_ps();
  __m256 c30 = _mm256_setzero_ps(), c31 = _mm256_setzero_ps();
  __m256 c40 = _mm256_setzero_ps(), c41 = _mm256_setzero_ps();
  __m256 c50 = _mm256_setzero_ps(), c51 = _mm256_setzero_ps();
  for (std::int64_t p = 0, q = 0; p < k; ++p, q += step, b += kCols) {
    const __m256 b0 = _mm256_loadu_ps(b);
    const __m256 b1 = _mm256_loadu_ps(b + 8);
    __m256 s = _mm256_broadcast_ss(a0 + q);
    c00 = _mm256_fmadd_ps(s, b0, c00);
    c01 = _mm256_fmadd_ps(s, b1, c01);
    s = _mm256_broadcast_ss(a1 + q);
    c10 = _mm256_fmadd_ps(s, b0, c10);
    c11 = _mm256_fmadd_ps(s, b1, c11);
    s = _mm256_broadcast_ss(a2 + q);
    c20 = _mm256_fmadd_ps(s, b0, c20);
    c21 = _mm256_fmadd_ps(s, b1, c21);
    s = _mm256_broadcast_ss(a3 + q);
    c30 = _mm256_fmadd_ps(s, b0, c30);
    c31 = _mm256_fmadd_ps(s, b1, c31);
    s = _mm256_broadcast_ss(a4 + q);
    c40 = _mm256_fmadd_ps(s, b0, c40);
    c41 = _mm256_fmadd_ps(s, b1, c41);
    s = _mm256_broadcast_ss(a5 + q);
    c50 = _mm256_fmadd_ps(s, b0, c50);
    c51 = _mm256_fmadd_ps(s, b1, c51);
  }
  alignas(32) float tile[kRows][kCols];
  _mm256_store_ps(tile[0], c00);
  _mm256_store_ps(tile[0] + 8, c01);
  _mm256_store_ps(tile[1], c10);
  _mm256_store_ps(tile[1] + 8, c11);
  _mm256_store_ps(tile[2], c20);
  _mm256_store_ps(tile[2] + 8, c21);
  _mm256_store_ps(tile[3], c30);
  _mm256_store_ps(tile[3] + 8, c31);
  _mm256_store_ps(tile[4], c40);
  _mm256_store_ps(tile[4] + 8, c41);
  _mm256_store_ps(tile[5], c50);
  _mm256_store_ps(tile[5] + 8, c51);
  if (cols == kCols) {
    StoreFullTileAvx2(tile[0], e, c, ldc, rows);
  } else {
    // StoreTile is SSE code: clear the upper register state first. GCC 12 emits no vzeroupper
    // before this call or the return after it, and the dirty state then made every later SSE
    // instruction slow (libm's log1pf in diffusion-pusht's Softplus ran 10x slower).
    _mm256_zeroupper();
    StoreTile(tile[0], kCols, e, c, ldc, rows, cols);
  }
}

// The epilogue's steps that are the same along a row (the row bias, added as 0 where there is
// none, as StoreTile does; the column bias; the row's scale and shift) on row i's two vectors.
__attribute__((target("avx512f"))) inline void RowSteps512(const Epilogue& e, std::int64_t i,
                                                           __m512& v0, __m512& v1) {
  const __m512 add = _mm512_set1_ps(e.row_bias == nullptr ? 0.0f : e.row_bias[i]);
  v0 = _mm512_add_ps(v0, add);
  v1 = _mm512_add_ps(v1, add);
  if (e.column_bias != nullptr) {
    v0 = _mm512_add_ps(v0, _mm512_loadu_ps(e.column_bias));
    v1 = _mm512_add_ps(v1, _mm512_loadu_ps(e.column_bias + 16));
  }
  if (e.row_scale != nullptr) {
    const __m512 scale = _mm512_set1_ps(e.row_scale[i]);
    v0 = _mm512_mul_ps(v0, scale);
    v1 = _mm512_mul_ps(v1, scale);
  }
  if (e.row_shift != nullptr) {
    const __m512 shift = _mm512_set1_ps(e.row_shift[i]);
    v0 = _mm512_add_ps(v0, shift);
    v1 = _mm512_add_ps(v1, shift);
  }
}

// Then the addend (the lanes of masks m0 and m1 read from `addend`, null for none) and ReLU.
__attribute__((target("avx512f"))) inline void FinalSteps512(const Epilogue& e, const float* addend,
                                                             __mmask16 m0, __mmask16 m1, __m512& v0,
                                                             __m512& v1) {
  if (addend != nullptr) {
    const __m512 a0 = _mm512_maskz_loadu_ps(m0, addend);
    const __m512 a1 = _mm512_maskz_loadu_ps(m1, addend + 16);
    v0 = e.addend_first ? _mm512_add_ps(a0, v0) : _mm512_add_ps(v0, a0);
    v1 = e.addend_first ? _mm512_add_ps(a1, v1) : _mm512_add_ps(v1, a1);
  }
  if (e.relu) {
    // max(0, v) returns v when v is NaN or -0, as the Relu op does. (The maskz form with all
    // lanes set: GCC 12 warns that plain _mm512_max_ps's undefined source is uninitialised.)
    const __m512 zero = _mm512_setzero_ps();
    v0 = _mm512_maskz_max_ps(0xFFFF, zero, v0);
    v1 = _mm512_maskz_max_ps(0xFFFF, zero, v1);
  }
}

// C tile [R, cols] = A [R rows][k] * B strip [k][32] with the epilogue, cols <= 32: R rows of
// accumulators only, so a product whose row count is no multiple of 8 (the 65 and 50 tokens of
// act-aloha's transformer) does not compute 8 rows for its last few. With `resume` the sums go on
// from the raw partial sums C holds (a deep product's earlier block of k); without `finish` they
// are stored raw for the next block, the epilogue left for the last. A float stored and loaded
// back is the same float, so every element is the same k-ordered chain of FMAs whatever R is and
// however k is blocked.
template <int R>
__attribute__((target("avx512f"))) void Tile512Rows(const float* const* a_rows, std::int64_t step,
                                                    const float* b, std::int64_t k,
                                                    const Epilogue& e, float* c, std::int64_t ldc,
                                                    std::int64_t cols, bool resume, bool finish) {
  const std::uint32_t mask = cols >= 32 ? 0xFFFFFFFFu : (1u << cols) - 1u;
  const __mmask16 m0 = static_cast<__mmask16>(mask), m1 = static_cast<__mmask16>(mask >> 16);
  __m512 acc[R][2];
  for (int i = 0; i < R; ++i) {
    acc[i][0] = resume ? _mm512_maskz_loadu_ps(m0, c + i * ldc) : _mm512_setzero_ps();
    acc[i][1] = resume ? _mm512_maskz_loadu_ps(m1, c + i * ldc + 16) : _mm512_setzero_ps();
  }
  const float* a[R];
  for (int i = 0; i < R; ++i) a[i] = a_rows[i];
  for (std::int64_t p = 0, q = 0; p < k; ++p, q += step, b += kCols512) {
    const __m512 b0 = _mm512_loadu_ps(b);
    const __m512 b1 = _mm512_loadu_ps(b + 16);
#pragma GCC unroll 8
    for (int i = 0; i < R; ++i) {
      const __m512 s = _mm512_set1_ps(a[i][q]);
      acc[i][0] = _mm512_fmadd_ps(s, b0, acc[i][0]);
      acc[i][1] = _mm512_fmadd_ps(s, b1, acc[i][1]);
    }
  }
  if (!finish) {
    for (int i = 0; i < R; ++i) {
      _mm512_mask_storeu_ps(c + i * ldc, m0, acc[i][0]);
      _mm512_mask_storeu_ps(c + i * ldc + 16, m1, acc[i][1]);
    }
    return;
  }
  if (cols == kCols512) {
    for (int i = 0; i < R; ++i) {
      __m512 v0 = acc[i][0], v1 = acc[i][1];
      RowSteps512(e, i, v0, v1);
      const float* addend = e.addend == nullptr ? nullptr : e.addend + i * e.addend_ld;
      FinalSteps512(e, addend, 0xFFFF, 0xFFFF, v0, v1);
      _mm512_storeu_ps(c + i * ldc, v0);
      _mm512_storeu_ps(c + i * ldc + 16, v1);
    }
    return;
  }
  alignas(64) float tile[R][kCols512];
  for (int i = 0; i < R; ++i) {
    _mm512_store_ps(tile[i], acc[i][0]);
    _mm512_store_ps(tile[i] + 16, acc[i][1]);
  }
  _mm256_zeroupper();  // as in Tile: StoreTile is SSE code
  StoreTile(tile[0], kCols512, e, c, ldc, R, cols);
}

// C tile [rows, cols] = A [rows][k] * B strip [k][32] with the epilogue, rows <= 8, cols <= 32,
// resumed and finished as Tile512Rows says. Row i of A is a_rows[i][0], a_rows[i][step], ...: a
// packed panel (step 8) or a row-major matrix (step 1).
void Tile512Part(const float* const* a_rows, std::int64_t step, const float* b, std::int64_t k,
                 const Epilogue& e, float* c, std::int64_t ldc, std::int64_t rows,
                 std::int64_t cols, bool resume, bool finish) {
  using RowsTile = void (*)(const float* const*, std::int64_t, const float*, std::int64_t,
                            const Epilogue&, float*, std::int64_t, std::int64_t, bool, bool);
  static constexpr RowsTile kTiles[kRows512] = {&Tile512Rows<1>, &Tile512Rows<2>, &Tile512Rows<3>,
                                                &Tile512Rows<4>, &Tile512Rows<5>, &Tile512Rows<6>,
                                                &Tile512Rows<7>, &Tile512Rows<8>};
  kTiles[rows - 1](a_rows, step, b, k, e, c, ldc, cols, resume, finish);
}

// The whole product of one tile: Tile's contract on the AVX-512 tile.
void Tile512(const float* const* a_rows, std::int64_t step, const float* b, std::int64_t k,
             const Epilogue& e, float* c, std::int64_t ldc, std::int64_t rows, std::int64_t cols) {
  Tile512Part(a_rows, step, b, k, e, c, ldc, rows, cols, false, true);
}

// A run of one tile's lanes that lands in one output row: lanes [lane, lane + len) go to C's
// column `column`.
struct Segment {
  std::int64_t lane, len, column;
};

// The segments of the padded-grid columns [q0, q0 + 32): positions oh * pitch + ow with
// ow < out_w and oh < out_h are stored at C's column oh * out_w + ow; the rest are dropped.
int Segments(const PaddedRowsB& b, std::int64_t q0, Segment* out) {
  int count = 0;
  for (std::int64_t q = q0; q < q0 + kCols512;) {
    const std::int64_t oh = q / b.pitch, ow = q % b.pitch;
    if (oh >= b.out_h) break;
    if (ow >= b.out_w) {
      q = (oh + 1) * b.pitch;
      continue;
    }
    const std::int64_t len = std::min(b.out_w - ow, q0 + kCols512 - q);
    out[count++] = {q - q0, len, oh * b.out_w + ow};
    q += len;
  }
  return count;
}

// C rows [0, rows) at the tile's segments = A panel [k][8] * B read in place from the padded
// input at b.padded + q0 + b.offsets[p], with the epilogue; each segment's lanes are moved to
// the front of the vectors and stored under a mask.
__attribute__((target("avx512f"))) void TilePadded512(const float* a, const PaddedRowsB& b,
                                                      std::int64_t q0, std::int64_t k,
                                                      const Epilogue& e, float* c, std::int64_t ldc,
                                                      std::int64_t rows) {
  Segment segments[kCols512 + 1];
  const int count = Segments(b, q0, segments);
  // The residual and the output are read and written once, long after they were last in cache:
  // ask for their lines now, a k-long product ahead.
  for (std::int64_t i = 0; i < rows; ++i) {
    for (int s = 0; s < count; ++s) {
      const std::int64_t column = segments[s].column, last = column + segments[s].len - 1;
      if (e.addend != nullptr) {
        _mm_prefetch(reinterpret_cast<const char*>(e.addend + i * e.addend_ld + column),
                     _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(e.addend + i * e.addend_ld + last), _MM_HINT_T0);
      }
      _mm_prefetch(reinterpret_cast<const char*>(c + i * ldc + column), _MM_HINT_T0);
      _mm_prefetch(reinterpret_cast<const char*>(c + i * ldc + last), _MM_HINT_T0);
    }
  }
  __m512 acc[kRows512][2];
  for (auto& row : acc) row[0] = row[1] = _mm512_setzero_ps();
  const float* base = b.padded + q0;
  for (std::int64_t p = 0; p < k; ++p, a += kRows512) {
    const float* row = base + b.offsets[p];
    const __m512 b0 = _mm512_loadu_ps(row);
    const __m512 b1 = _mm512_loadu_ps(row + 16);
#pragma GCC unroll 8
    for (std::int64_t i = 0; i < kRows512; ++i) {
      const __m512 s = _mm512_set1_ps(a[i]);
      acc[i][0] = _mm512_fmadd_ps(s, b0, acc[i][0]);
      acc[i][1] = _mm512_fmadd_ps(s, b1, acc[i][1]);
    }
  }
  const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (std::int64_t i = 0; i < rows; ++i) {
    __m512 r0 = acc[i][0], r1 = acc[i][1];
    RowSteps512(e, i, r0, r1);
    for (int s = 0; s < count; ++s) {
      const Segment& g = segments[s];
      // lanes lane.. of [r0 r1] to the front: v0[j] = [r0 r1][lane + j] and v1[j] = r1[lane + j]
      // (lanes past the segment, len <= 32 - lane, are never stored)
      const __m512i index = _mm512_add_epi32(iota, _mm512_set1_epi32(static_cast<int>(g.lane)));
      __m512 v0 = _mm512_permutex2var_ps(r0, index, r1);
      __m512 v1 = _mm512_permutex2var_ps(r1, index, _mm512_setzero_ps());
      const std::uint32_t mask = g.len >= 32 ? 0xFFFFFFFFu : (1u << g.len) - 1u;
      const __mmask16 m0 = static_cast<__mmask16>(mask), m1 = static_cast<__mmask16>(mask >> 16);
      const float* addend = e.addend == nullptr ? nullptr : e.addend + i * e.addend_ld + g.column;
      FinalSteps512(e, addend, m0, m1, v0, v1);
      _mm512_mask_storeu_ps(c + i * ldc + g.column, m0, v0);
      _mm512_mask_storeu_ps(c + i * ldc + g.column + 16, m1, v1);
    }
  }
}

// raw [P][kChannelGroup] = (resume ? raw : 0) + the tile's P positions of B times W [k][NB * 16]:
// B's row p at the tile's positions is x[offsets[p]], x[offsets[p] + S], x[offsets[p] + 2 S], ...
template <int NB, int P, int S>
__attribute__((target("avx512f"))) void ChannelTile(const float* w, const float* x,
                                                    const std::int32_t* offsets, std::int64_t k,
                                                    float* raw, bool resume) {
  __m512 acc[P][NB];
#pragma GCC unroll 12
  for (int j = 0; j < P; ++j) {
#pragma GCC unroll 4
    for (int o = 0; o < NB; ++o) {
      acc[j][o] = resume ? _mm512_loadu_ps(raw + j * kChannelGroup + o * 16) : _mm512_setzero_ps();
    }
  }
  for (std::int64_t p = 0; p < k; ++p, w += NB * 16) {
    const float* row = x + offsets[p];
    // The input line 32 floats (three to five tiles) ahead on this row. A strided convolution
    // reads each row of its phase planes for fewer output rows than a stride-1 one reads its
    // input's, so more of them come from L3; asked for ahead they cost no wait. Paired in one
    // process (with 64-channel groups still split into halves): ResNet-18's strided conv1s 0.69
    // to 0.77 (layer 2) and 0.86 to 0.95 (layer 3), its 7x7 stem 0.97, its stride-1
    // convolutions within 1 %; 64 or 96 floats ahead did about the same.
    _mm_prefetch(reinterpret_cast<const char*>(row + kChannelPrefetch), _MM_HINT_T0);
    __m512 weight[NB];
#pragma GCC unroll 4
    for (int o = 0; o < NB; ++o) weight[o] = _mm512_loadu_ps(w + o * 16);
#pragma GCC unroll 12
    for (int j = 0; j < P; ++j) {
      const __m512 s = _mm512_set1_ps(row[j * S]);
#pragma GCC unroll 4
      for (int o = 0; o < NB; ++o) acc[j][o] = _mm512_fmadd_ps(s, weight[o], acc[j][o]);
    }
  }
#pragma GCC unroll 12
  for (int j = 0; j < P; ++j) {
#pragma GCC unroll 4
    for (int o = 0; o < NB; ++o) _mm512_storeu_ps(raw + j * kChannelGroup + o * 16, acc[j][o]);
  }
}

using ChannelTileFn = void (*)(const float*, const float*, const std::int32_t*, std::int64_t,
                               float*, bool);
template <int NB, int S, std::size_t... P>
constexpr std::array<ChannelTileFn, sizeof...(P)> ChannelTilesOf(std::index_sequence<P...>) {
  return {&ChannelTile<NB, static_cast<int>(P) + 1, S>...};
}
// A tile's positions by its vectors [vectors - 1]: at least 12 accumulators (FMA latency) and
// at most 24
constexpr std::array<std::int64_t, 4> kChannelTilePositionsOf = {12, 12, 8, 6};
// The tiles by [step - 1][vectors - 1][positions - 1], a row's positions 1 or 2 floats apart
template <int S>
constexpr std::array<std::array<ChannelTileFn, 12>, 4> kChannelTilesOf = {
    ChannelTilesOf<1, S>(std::make_index_sequence<12>()),
    ChannelTilesOf<2, S>(std::make_index_sequence<12>()),
    ChannelTilesOf<3, S>(std::make_index_sequence<12>()),
    ChannelTilesOf<4, S>(std::make_index_sequence<12>())};
constexpr std::array<std::array<std::array<ChannelTileFn, 12>, 4>, 2> kChannelTiles = {
    kChannelTilesOf<1>, kChannelTilesOf<2>};

// rows[r] = channel r of the 16 positions from `first`, for r < 4 (kChannelGroup floats a
// position): 16 loads of four channels each, then a 4 x 4 transpose within every 128-bit lane.
__attribute__((target("avx512f"))) inline void LoadFourChannels(const float* first,
                                                                __m512 rows[4]) {
  __m512 z[4];
#pragma GCC unroll 4
  for (int a = 0; a < 4; ++a) {
    // lane l of z[a] is position 4 l + a
    z[a] = _mm512_zextps128_ps512(_mm_loadu_ps(first + a * kChannelGroup));
    z[a] = _mm512_insertf32x4(z[a], _mm_loadu_ps(first + (4 + a) * kChannelGroup), 1);
    z[a] = _mm512_insertf32x4(z[a], _mm_loadu_ps(first + (8 + a) * kChannelGroup), 2);
    z[a] = _mm512_insertf32x4(z[a], _mm_loadu_ps(first + (12 + a) * kChannelGroup), 3);
  }
  const __m512 t0 = _mm512_maskz_unpacklo_ps(0xFFFF, z[0], z[1]);
  const __m512 t1 = _mm512_maskz_unpackhi_ps(0xFFFF, z[0], z[1]);
  const __m512 t2 = _mm512_maskz_unpacklo_ps(0xFFFF, z[2], z[3]);
  const __m512 t3 = _mm512_maskz_unpackhi_ps(0xFFFF, z[2], z[3]);
  rows[0] = _mm512_maskz_shuffle_ps(0xFFFF, t0, t2, 0x44);
  rows[1] = _mm512_maskz_shuffle_ps(0xFFFF, t0, t2, 0xEE);
  rows[2] = _mm512_maskz_shuffle_ps(0xFFFF, t1, t3, 0x44);
  rows[3] = _mm512_maskz_shuffle_ps(0xFFFF, t1, t3, 0xEE);
}

// C row i's 32 columns from q = [v0 v1] with the epilogue, under the masks.
__attribute__((target("avx512f"))) inline void StoreBandRow(const Epilogue& t, std::int64_t i,
                                                            std::int64_t q, __mmask16 m0,
                                                            __mmask16 m1, __m512 v0, __m512 v1,
                                                            float* c, std::int64_t ldc) {
  RowSteps512(t, i, v0, v1);
  FinalSteps512(t, t.addend == nullptr ? nullptr : t.addend + i * t.addend_ld, m0, m1, v0, v1);
  _mm512_mask_storeu_ps(c + i * ldc + q, m0, v0);
  _mm512_mask_storeu_ps(c + i * ldc + q + 16, m1, v1);
}

// The rows of C that StoreChannelBand writes in one pass over a band. Each C row (and residual
// row) is a stream of its own, and the hardware prefetcher follows a few at once. ResNet-18 at
// 480x640, paired against all 64 rows per 32 columns as before: 4 rows 0.924 and 0.930 with
// gathers; with the transposes 8, 16, 32 and 64 rows 0.95 of 4 rows, within 0.5 % of each other.
constexpr std::int64_t kStoreRows = 16;

// C rows [0, lanes) at columns [0, count) = a band's raw sums (position-major, kChannelGroup
// floats a position) with the epilogue, 32 columns at a time as TilePadded512 stores them: four
// rows at a time transposed out of the band, and a last short block of columns gathered. (Whole
// 16 x 16 transposes through an L1 buffer were 1 to 15 % slower than gathers; these 4 x 4 ones,
// which need no buffer, made ResNet-18 3 % faster than gathers.)
__attribute__((target("avx512f"))) void StoreChannelBand(const float* raw, std::int64_t lanes,
                                                         std::int64_t count, const Epilogue& e,
                                                         float* c, std::int64_t ldc) {
  const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i across = _mm512_mullo_epi32(iota, _mm512_set1_epi32(kChannelGroup));
  for (std::int64_t r0 = 0; r0 < lanes; r0 += kStoreRows) {
    const std::int64_t r1 = std::min(lanes, r0 + kStoreRows);
    for (std::int64_t q = 0; q < count; q += kCols512) {
      const std::int64_t len = std::min(kCols512, count - q);
      const Epilogue t = AtTile(e, 0, q);
      const float* first = raw + q * kChannelGroup;
      if (len == kCols512) {
        // (channels past `lanes` are read from the band's 64 and never stored)
        for (std::int64_t i0 = r0; i0 < r1; i0 += 4) {
          __m512 low[4], high[4];
          LoadFourChannels(first + i0, low);
          LoadFourChannels(first + 16 * kChannelGroup + i0, high);
          for (std::int64_t i = i0; i < std::min(r1, i0 + 4); ++i) {
            StoreBandRow(t, i, q, 0xFFFF, 0xFFFF, low[i - i0], high[i - i0], c, ldc);
          }
        }
        continue;
      }
      const std::uint32_t mask = (1u << len) - 1u;
      const __mmask16 m0 = static_cast<__mmask16>(mask), m1 = static_cast<__mmask16>(mask >> 16);
      for (std::int64_t i = r0; i < r1; ++i) {
        const __m512 v0 = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m0, across, first + i, 4);
        const __m512 v1 = len <= 16 ? _mm512_setzero_ps()
                                    : _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m1, across,
                                                               first + 16 * kChannelGroup + i, 4);
        StoreBandRow(t, i, q, m0, m1, v0, v1, c, ldc);
      }
    }
  }
}

#endif

}  // namespace

// One CPU probe for every AVX2/FMA path (vector_math.h).
bool PackedSgemm::Available() { return VectorMathAvailable(); }

void PackedSgemm::PackA(const float* a, std::int64_t m, std::int64_t k, std::int64_t lda) {
  m_ = m;
  k_ = k;
  wide_ = HasAvx512();
  const std::int64_t rows = wide_ ? kRows512 : kRows;
  const std::int64_t panels = (m + rows - 1) / rows;
  // (one panel's worth at least: with k = 0 the tiles' row pointers still point into it)
  packed_.resize(static_cast<std::size_t>(std::max<std::int64_t>(panels * k, 1) * rows));
  float* dst = packed_.data();
  for (std::int64_t panel = 0; panel < panels; ++panel) {
    const std::int64_t i0 = panel * rows;
    for (std::int64_t p = 0; p < k; ++p) {
      for (std::int64_t i = 0; i < rows; ++i) {
        *dst++ = i0 + i < m ? a[(i0 + i) * lda + p] : 0.0f;
      }
    }
  }
}

void PackedSgemm::Multiply(const StripSource& b, std::int64_t n, const Epilogue& epilogue, float* c,
                           std::int64_t ldc, std::vector<float>& scratch) const {
#ifdef RSIM_SGEMM_AVX2
  const std::int64_t rows = wide_ ? kRows512 : kRows;
  const std::int64_t width = wide_ ? kCols512 : kCols;
  const auto tile = wide_ ? &Tile512 : &Tile;
  const std::int64_t panels = (m_ + rows - 1) / rows;
  if (wide_ && k_ > 2 * kBlockDepth512) return MultiplyBlocked(b, n, epilogue, c, ldc, scratch);
  scratch.resize(static_cast<std::size_t>(k_ * width));
  for (std::int64_t j0 = 0; j0 < n; j0 += width) {
    const std::int64_t cols = std::min(width, n - j0);
    float* strip = scratch.data();
    b.Fill(j0, cols, width, 0, k_, strip);
    for (std::int64_t panel = 0; panel < panels; ++panel) {
      const std::int64_t i0 = panel * rows;
      const float* a_rows[kRows512];
      for (std::int64_t i = 0; i < rows; ++i) a_rows[i] = packed_.data() + panel * k_ * rows + i;
      const Epilogue e = AtTile(epilogue, i0, j0);
      tile(a_rows, rows, strip, k_, e, c + i0 * ldc + j0, ldc, std::min(rows, m_ - i0), cols);
    }
  }
#else
  (void)b, (void)n, (void)epilogue, (void)c, (void)ldc, (void)scratch;
#endif
}

// Multiply on the AVX-512 tile for a product deeper than 2 * kBlockDepth512, k in blocks of
// about kBlockDepth512 rows (whole input channels of a convolution): each block of B fills a
// strip that every panel then multiplies, and the same block of every panel's A (m x depth
// floats, 1 MiB at most for 512 output channels) stays in L2 from one strip to the next instead
// of all of A streaming from memory for every strip (9 MB for lerobot's layer-4 convolutions).
// On a quiet host the two take about the same time; with the memory shared with busy neighbours,
// lerobot's ResNet-18 ran 15 to 25 % faster blocked. The partial sums wait in C between blocks
// (Tile512Rows), so the bits are those of the unblocked product.
void PackedSgemm::MultiplyBlocked(const StripSource& b, std::int64_t n, const Epilogue& epilogue,
                                  float* c, std::int64_t ldc, std::vector<float>& scratch) const {
#ifdef RSIM_SGEMM_AVX2
  const std::int64_t group = b.RowGroup();
  const std::int64_t depth = std::max(group, kBlockDepth512 / group * group);
  const std::int64_t panels = (m_ + kRows512 - 1) / kRows512;
  scratch.resize(static_cast<std::size_t>(depth * kCols512));
  for (std::int64_t p0 = 0; p0 < k_; p0 += depth) {
    const std::int64_t rows = std::min(depth, k_ - p0);
    const bool resume = p0 > 0, finish = p0 + rows == k_;
    for (std::int64_t j0 = 0; j0 < n; j0 += kCols512) {
      const std::int64_t cols = std::min(kCols512, n - j0);
      b.Fill(j0, cols, kCols512, p0, rows, scratch.data());
      for (std::int64_t panel = 0; panel < panels; ++panel) {
        const std::int64_t i0 = panel * kRows512;
        const float* a_rows[kRows512];
        for (std::int64_t i = 0; i < kRows512; ++i) {
          a_rows[i] = packed_.data() + (panel * k_ + p0) * kRows512 + i;
        }
        Tile512Part(a_rows, kRows512, scratch.data(), rows, AtTile(epilogue, i0, j0),
                    c + i0 * ldc + j0, ldc, std::min(kRows512, m_ - i0), cols, resume, finish);
      }
    }
  }
#else
  (void)b, (void)n, (void)epilogue, (void)c, (void)ldc, (void)scratch;
#endif
}

bool PackedSgemm::PaddedAvailable() const { return wide_; }

void PackedSgemm::MultiplyPadded(const PaddedRowsB& b, const Epilogue& epilogue, float* c,
                                 std::int64_t ldc) const {
#ifdef RSIM_SGEMM_AVX2
  const std::int64_t panels = (m_ + kRows512 - 1) / kRows512;
  const std::int64_t columns = b.out_h * b.pitch;  // the padded grid's positions
  for (std::int64_t q0 = 0; q0 < columns; q0 += kCols512) {
    for (std::int64_t panel = 0; panel < panels; ++panel) {
      const std::int64_t i0 = panel * kRows512;
      TilePadded512(packed_.data() + panel * k_ * kRows512, b, q0, k_, AtTile(epilogue, i0, 0),
                    c + i0 * ldc, ldc, std::min(kRows512, m_ - i0));
    }
  }
#else
  (void)b, (void)epilogue, (void)c, (void)ldc;
#endif
}

// The first 64-byte boundary at or after `p` (a buffer allocated 16 floats longer).
template <typename T>
T* Aligned64(T* p) {
  const auto address = reinterpret_cast<std::uintptr_t>(p);
  return reinterpret_cast<T*>((address + 63) & ~std::uintptr_t{63});
}

bool ChannelTiledConv::Available() { return HasAvx512(); }

void ChannelTiledConv::Pack(const float* w, std::int64_t m, std::int64_t k) {
  m_ = m;
  k_ = k;
  packed_.resize(static_cast<std::size_t>((m + 15) / 16 * 16 * k + 16));
  float* dst = Aligned64(packed_.data());
  for (std::int64_t g0 = 0; g0 < m; g0 += kChannelGroup) {
    const std::int64_t lanes = std::min(kChannelGroup, (m - g0 + 15) / 16 * 16);
    for (std::int64_t p = 0; p < k; ++p) {
      for (std::int64_t l = 0; l < lanes; ++l) *dst++ = g0 + l < m ? w[(g0 + l) * k + p] : 0.0f;
    }
  }
}

void ChannelTiledConv::Multiply(const PaddedRowsB& b, const Epilogue& epilogue, float* c,
                                std::int64_t ldc, std::vector<float>& scratch) const {
#ifdef RSIM_SGEMM_AVX2
  if (b.out_h <= 0 || b.out_w <= 0) return;
  const std::int64_t band_rows = std::clamp<std::int64_t>(kChannelBand / b.out_w, 1, b.out_h);
  scratch.resize(static_cast<std::size_t>(band_rows * b.out_w * kChannelGroup + 16));
  float* raw = Aligned64(scratch.data());
  for (std::int64_t g0 = 0; g0 < m_; g0 += kChannelGroup) {
    const std::int64_t lanes = std::min(kChannelGroup, m_ - g0);
    const std::int64_t vectors = (lanes + 15) / 16;
    // (A full group ran as two halves of 32 channels by 12 positions over wide rows where its
    // weights stream from L2, until the tiles prefetched their input: since then halves made
    // ResNet-18's 3x3 convolutions 3 to 7 % slower, the whole network 3.6 %.)
    const auto& tiles =
        kChannelTiles[static_cast<std::size_t>(b.step - 1)][static_cast<std::size_t>(vectors - 1)];
    const std::int64_t tile_positions =
        kChannelTilePositionsOf[static_cast<std::size_t>(vectors - 1)];
    const float* w = Aligned64(packed_.data()) + g0 * k_;  // earlier groups: kChannelGroup lanes
    // A row's tiles: full ones and a shorter last one, or, where that one would have under half
    // the positions (fewer accumulators than the FMA latency wants), all of about equal size:
    // layer 4's rows of 20 as 4 x 5 instead of 6, 6, 6, 2 ran 5 % faster, while rows of 40 as
    // 6 x 6 + 4 ran as fast as 5 x 6 + 2 x 5 or up to 2 % faster.
    const std::int64_t row_tiles = (b.out_w + tile_positions - 1) / tile_positions;
    const std::int64_t short_tile = b.out_w % tile_positions;
    const bool even = short_tile != 0 && short_tile < (tile_positions + 1) / 2;
    for (std::int64_t oh0 = 0; oh0 < b.out_h; oh0 += band_rows) {
      const std::int64_t rows = std::min(band_rows, b.out_h - oh0);
      // (one block even for k = 0, a convolution of no input channels: its sums are 0)
      for (std::int64_t p0 = 0; p0 == 0 || p0 < k_; p0 += kChannelDepth) {
        const std::int64_t depth = std::min(kChannelDepth, k_ - p0);
        for (std::int64_t oh = 0; oh < rows; ++oh) {
          for (std::int64_t t = 0, ow = 0, positions = 0; t < row_tiles; ++t, ow += positions) {
            positions = even ? b.out_w / row_tiles + (t < b.out_w % row_tiles ? 1 : 0)
                             : std::min(tile_positions, b.out_w - ow);
            tiles[static_cast<std::size_t>(positions - 1)](
                w + p0 * vectors * 16, b.padded + (oh0 + oh) * b.pitch + ow * b.step,
                b.offsets + p0, depth, raw + (oh * b.out_w + ow) * kChannelGroup, p0 > 0);
          }
        }
      }
      StoreChannelBand(raw, lanes, rows * b.out_w, AtTile(epilogue, g0, oh0 * b.out_w),
                       c + g0 * ldc + oh0 * b.out_w, ldc);
    }
  }
#else
  (void)b, (void)epilogue, (void)c, (void)ldc, (void)scratch;
#endif
}

void RowMajorStrips::Fill(std::int64_t j0, std::int64_t cols, std::int64_t width, std::int64_t p0,
                          std::int64_t rows, float* strip) const {
  for (std::int64_t p = p0; p < p0 + rows; ++p) {
    const float* src = b_ + p * ldb_ + j0;
    float* dst = strip + (p - p0) * width;
    std::copy(src, src + cols, dst);
    std::fill(dst + cols, dst + width, 0.0f);
  }
}

void RightPackedSgemm::PackB(const float* b, std::int64_t k, std::int64_t n, std::int64_t ldb) {
  k_ = k;
  n_ = n;
  wide_ = HasAvx512();
  const std::int64_t width = wide_ ? kCols512 : kCols;
  const std::int64_t strips = (n + width - 1) / width;
  packed_.resize(static_cast<std::size_t>(strips * k * width));
  const RowMajorStrips source(b, k, ldb);
  for (std::int64_t strip = 0; strip < strips; ++strip) {
    const std::int64_t j0 = strip * width;
    source.Fill(j0, std::min(width, n - j0), width, 0, k, packed_.data() + strip * k * width);
  }
}

void RightPackedSgemm::Multiply(const float* a, std::int64_t m, std::int64_t lda,
                                const Epilogue& epilogue, float* c, std::int64_t ldc) const {
#ifdef RSIM_SGEMM_AVX2
  const std::int64_t rows = wide_ ? kRows512 : kRows;
  const std::int64_t width = wide_ ? kCols512 : kCols;
  const auto tile = wide_ ? &Tile512 : &Tile;
  // B's columns a block at a time, every row panel of A across one block before the next: the
  // block stays in L2 while A's panels pass it. Panel by panel across all of B, as before, read
  // the whole of B (6.5 MB for lerobot's ACT's 512 x 3200 feed-forward weight) from L3 for
  // every 8 rows. Paired in one process: lerobot's ACT at 240x320 0.955, at 480x640 0.965;
  // blocks of 512 or 768 KiB the same.
  const std::int64_t block =
      std::max(width, kRightBlockBytes / (std::max<std::int64_t>(k_, 1) * 4) / width * width);
  for (std::int64_t b0 = 0; b0 < n_; b0 += block) {
    const std::int64_t b1 = std::min(n_, b0 + block);
    for (std::int64_t i0 = 0; i0 < m; i0 += rows) {
      // Rows past m repeat the last one: read, never stored.
      const float* a_rows[kRows512];
      for (std::int64_t i = 0; i < rows; ++i) a_rows[i] = a + std::min(i0 + i, m - 1) * lda;
      for (std::int64_t j0 = b0; j0 < b1; j0 += width) {
        const Epilogue e = AtTile(epilogue, i0, j0);
        tile(a_rows, 1, packed_.data() + j0 / width * k_ * width, k_, e, c + i0 * ldc + j0, ldc,
             std::min(rows, m - i0), std::min(width, n_ - j0));
      }
    }
  }
#else
  (void)a, (void)m, (void)lda, (void)epilogue, (void)c, (void)ldc;
#endif
}

}  // namespace rsim::nn::ops
