// CONV_2D: input [N, H, W, C], filter [O, KH, KW, C], optional bias [O] -> [N, OH, OW, O].
// im2col rows (one per output pixel, KH*KW*C taps, zeros in the padding) times the filter as
// one Eigen GEMM per thread's block of rows (or of filters, when there are fewer pixels than
// filters); a 1x1 stride-1 convolution is the GEMM alone.
#include <Eigen/Core>
#include <algorithm>
#include <cstring>

#include "handsplatter/nn/ops/activation.h"
#include "handsplatter/nn/ops/parallel_rows.h"
#include "handsplatter/nn/ops/registry.h"
#include "handsplatter/nn/ops/window.h"

namespace hs::nn {

namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct ConvShape {
  int n, h, w, c, o, kh, kw;
  Window1D y, x;
  bool direct;  // the input already is the im2col matrix
};

ConvShape conv_shape(const Node& node) {
  const Tensor& input = node.input(0);
  const Tensor& filter = node.input(1);
  node.require_rank(input, 4, "input");
  node.require_rank(filter, 4, "filter");
  const OpOptions& o = node.options();
  ConvShape s{input.dim(0), input.dim(1), input.dim(2), input.dim(3), filter.dim(0), filter.dim(1), filter.dim(2), {}, {}, false};
  if (filter.dim(3) != s.c) {
    node.fail("filter " + shape_string(filter.shape) + " does not match input channels " + std::to_string(s.c));
  }
  s.y = make_window(node, o.padding, s.h, s.kh, o.stride_h, o.dilation_h, "height");
  s.x = make_window(node, o.padding, s.w, s.kw, o.stride_w, o.dilation_w, "width");
  s.direct = s.kh == 1 && s.kw == 1 && o.stride_h == 1 && o.stride_w == 1;
  return s;
}

void prepare(Node& node) {
  node.require_float_inputs();
  const ConvShape s = conv_shape(node);
  if (node.has_input(2)) {
    const Tensor& bias = node.input(2);
    if (bias.rank() != 1 || bias.dim(0) != s.o) node.fail("bias " + shape_string(bias.shape) + " does not match " + std::to_string(s.o) + " filters");
  }
  activation_clamp(node, node.options().activation);
  node.output(0).shape = {s.n, s.y.out, s.x.out, s.o};
  if (!s.direct) {
    node.scratch_floats = static_cast<std::size_t>(s.n) * s.y.out * s.x.out * s.kh * s.kw * s.c;
  }
}

// Row `p` of the im2col matrix: the KH*KW*C input values under output pixel p.
void im2col_row(const ConvShape& s, const float* input, std::size_t p, float* row) {
  const int ox = static_cast<int>(p % s.x.out);
  const int oy = static_cast<int>(p / s.x.out % s.y.out);
  const int n = static_cast<int>(p / s.x.out / s.y.out);
  const std::size_t channel_bytes = sizeof(float) * s.c;
  const int ix0 = ox * s.x.stride - s.x.pad_before;
  // With undilated columns all inside the image, a kernel row is one contiguous run of KW*C.
  const bool whole_rows = s.x.dilation == 1 && ix0 >= 0 && ix0 + s.kw <= s.w;
  for (int ky = 0; ky < s.kh; ++ky) {
    const int iy = oy * s.y.stride - s.y.pad_before + ky * s.y.dilation;
    if (whole_rows && iy >= 0 && iy < s.h) {
      std::memcpy(row, input + ((static_cast<std::size_t>(n) * s.h + iy) * s.w + ix0) * s.c, channel_bytes * s.kw);
      row += static_cast<std::size_t>(s.kw) * s.c;
      continue;
    }
    for (int kx = 0; kx < s.kw; ++kx, row += s.c) {
      const int ix = ox * s.x.stride - s.x.pad_before + kx * s.x.dilation;
      if (iy < 0 || iy >= s.h || ix < 0 || ix >= s.w) {
        std::memset(row, 0, channel_bytes);
      } else {
        std::memcpy(row, input + ((static_cast<std::size_t>(n) * s.h + iy) * s.w + ix) * s.c, channel_bytes);
      }
    }
  }
}

// An op's work is cut into at most kTiles tiles (fewer where a tile would hold under
// kMinTile pixels or 16 filters): few enough that each GEMM is big, enough for any thread
// count up to kTiles to share them evenly.
constexpr std::size_t kTiles = 8, kMinTile = 32;

// [0, n) in `tiles` near-equal tiles of whole `unit`s: the tile size.
std::size_t tile_size(std::size_t n, std::size_t tiles, std::size_t unit) {
  const std::size_t size = (n + tiles - 1) / tiles;
  return (size + unit - 1) / unit * unit;
}

void eval(const Node& node, const EvalContext& context) {
  const ConvShape s = conv_shape(node);
  const Clamp clamp = activation_clamp(node, node.options().activation);
  const float* input = node.input(0).data;
  const float* bias = node.has_input(2) ? node.input(2).data : nullptr;
  float* output = node.output(0).data;
  const std::size_t pixels = static_cast<std::size_t>(s.n) * s.y.out * s.x.out;
  const Eigen::Index k = static_cast<Eigen::Index>(s.kh) * s.kw * s.c;
  const Eigen::Map<const RowMatrix> filter(node.input(1).data, s.o, k);
  const double work = static_cast<double>(pixels) * k * s.o;
  if (pixels == 0 || s.o == 0) return;  // an empty tensor: nothing to compute, no tile to size
  // The work goes in tiles whose size depends on the op alone, one GEMM each, and threads take
  // whole tiles: Eigen blocks a GEMM by its size, which orders the sums, so a tile gives the same
  // values on any number of threads. Each GEMM packs all of the operand it does not split; with
  // fewer pixels than filters (the late 7x7 and 14x14 layers) the weights are the bigger
  // operand, so split them.
  if (s.direct && pixels < static_cast<std::size_t>(s.o)) {
    const Eigen::Map<const RowMatrix> patches(input, static_cast<Eigen::Index>(pixels), k);
    const auto filters = static_cast<std::size_t>(s.o);
    const std::size_t columns = tile_size(filters, std::clamp<std::size_t>(filters / 16, 1, kTiles), 16);
    const std::size_t blocks = (filters + columns - 1) / columns;
    for_rows(context, blocks, work / blocks, [&](std::size_t begin, std::size_t end) {
      for (std::size_t block = begin; block < end; ++block) {
        const auto first = static_cast<Eigen::Index>(block * columns);
        const auto count = std::min<Eigen::Index>(first + static_cast<Eigen::Index>(columns), s.o) - first;
        Eigen::Map<RowMatrix, 0, Eigen::OuterStride<>> out(output + first, static_cast<Eigen::Index>(pixels), count,
                                                           Eigen::OuterStride<>(s.o));
        out.noalias() = patches * filter.middleRows(first, count).transpose();
        if (bias != nullptr) out.rowwise() += Eigen::Map<const Eigen::RowVectorXf>(bias + first, count);
        for (Eigen::Index r = 0; r < out.rows(); ++r) clamp_in_place(&out(r, 0), static_cast<std::size_t>(count), clamp);
      }
    });
    return;
  }
  const std::size_t rows_per_tile = tile_size(pixels, std::clamp<std::size_t>(pixels / kMinTile, 1, kTiles), 1);
  const std::size_t tiles = (pixels + rows_per_tile - 1) / rows_per_tile;
  for_rows(context, tiles, static_cast<double>(rows_per_tile) * k * s.o, [&](std::size_t begin, std::size_t end) {
    for (std::size_t tile = begin; tile < end; ++tile) {
      const std::size_t first = tile * rows_per_tile, last = std::min(first + rows_per_tile, pixels);
      const auto rows = static_cast<Eigen::Index>(last - first);
      const float* patches = input + first * k;
      if (!s.direct) {
        float* scratch = context.scratch + first * k;
        for (std::size_t p = first; p < last; ++p) im2col_row(s, input, p, scratch + (p - first) * k);
        patches = scratch;
      }
      Eigen::Map<RowMatrix> out(output + first * s.o, rows, s.o);
      out.noalias() = Eigen::Map<const RowMatrix>(patches, rows, k) * filter.transpose();
      if (bias != nullptr) out.rowwise() += Eigen::Map<const Eigen::RowVectorXf>(bias, s.o);
      clamp_in_place(out.data(), out.size(), clamp);
    }
  });
}

}  // namespace

// Version 1 only: later versions add hybrid and integer variants, which are not implemented.
const OpKernel kConv2DKernel{BuiltinOp::kConv2D, 1, options_type::kConv2D, 2, 3, 1, prepare, eval};

}  // namespace hs::nn
