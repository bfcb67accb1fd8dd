#include "perception/occnet/deformable_sampling.hpp"

#include <ATen/Parallel.h>

#include <cmath>
#include <stdexcept>

namespace occloop {
namespace {

// The corners of one sampling location on a level and their interpolation weights (zero padding:
// corners outside the level are left out). Pixel coordinate x = location x W - 0.5 per axis.
template <int D>
struct Corners {
  int count = 0;
  std::array<int64_t, 8> cell{};
  std::array<float, 8> weight{};
  std::array<std::array<float, 3>, 8> slope{};  // d weight / d location, per axis
};

// kSlopes: with the weights' derivatives (the backward pass needs them, the forward not).
template <int D, bool kSlopes>
Corners<D> cornersOf(const float* loc, const std::array<int64_t, 3>& size) {
  Corners<D> c;
  int64_t base[3];
  float frac[3];
  for (int a = 0; a < D; ++a) {
    const float p = loc[a] * static_cast<float>(size[a]) - 0.5f;
    const float f = std::floor(p);
    base[a] = static_cast<int64_t>(f);
    frac[a] = p - f;
  }
  for (int corner = 0; corner < (1 << D); ++corner) {
    int64_t idx[3];
    float w = 1.0f;
    bool inside = true;
    for (int a = 0; a < D; ++a) {
      const int up = (corner >> a) & 1;
      idx[a] = base[a] + up;
      inside = inside && idx[a] >= 0 && idx[a] < size[a];
      w *= up ? frac[a] : 1.0f - frac[a];
    }
    if (!inside) continue;
    const int k = c.count++;
    c.cell[k] = D == 3 ? (idx[2] * size[1] + idx[1]) * size[0] + idx[0] : idx[1] * size[0] + idx[0];
    c.weight[k] = w;
    if (!kSlopes) continue;
    for (int a = 0; a < D; ++a) {  // the product's derivative along axis a, times dp/dloc = size
      float s = static_cast<float>(size[a]);
      for (int b = 0; b < D; ++b) {
        if (b == a) continue;
        const int up = (corner >> b) & 1;
        s *= up ? frac[b] : 1.0f - frac[b];
      }
      c.slope[k][a] = ((corner >> a) & 1) ? s : -s;
    }
  }
  return c;
}

struct Dims {
  int64_t n, q, heads, levels, points, hd;
};

Dims dimsOf(const std::vector<torch::Tensor>& values, const torch::Tensor& locations) {
  return {locations.size(0), locations.size(1), locations.size(2), locations.size(3), locations.size(4), values[0].size(3)};
}

template <int D>
void forwardKernel(const std::vector<torch::Tensor>& values, const LevelShapes& shapes, const torch::Tensor& locations,
                   const torch::Tensor& weights, torch::Tensor& out) {
  const Dims d = dimsOf(values, locations);
  const float* loc = locations.data_ptr<float>();
  const float* w = weights.data_ptr<float>();
  float* o = out.data_ptr<float>();
  at::parallel_for(0, d.n * d.q, 64, [&](int64_t begin, int64_t end) {
    for (int64_t nq = begin; nq < end; ++nq) {
      const int64_t n = nq / d.q;
      for (int64_t h = 0; h < d.heads; ++h) {
        float* oh = o + (nq * d.heads + h) * d.hd;
        for (int64_t l = 0; l < d.levels; ++l) {
          const float* v = values[static_cast<std::size_t>(l)].data_ptr<float>() +
                           (n * d.heads + h) * values[static_cast<std::size_t>(l)].size(2) * d.hd;
          for (int64_t p = 0; p < d.points; ++p) {
            const int64_t s = (((nq * d.heads + h) * d.levels + l) * d.points + p);
            const Corners<D> c = cornersOf<D, false>(loc + s * D, shapes[static_cast<std::size_t>(l)]);
            for (int k = 0; k < c.count; ++k) {
              const float cw = w[s] * c.weight[k];
              const float* vc = v + c.cell[k] * d.hd;
              for (int64_t ch = 0; ch < d.hd; ++ch) oh[ch] += cw * vc[ch];
            }
          }
        }
      }
    }
  });
}

// Per (n, head) task: its values' gradient is its own, so no two tasks write the same memory.
template <int D>
void backwardKernel(const std::vector<torch::Tensor>& values, const LevelShapes& shapes, const torch::Tensor& locations,
                    const torch::Tensor& weights, const torch::Tensor& grad_out, std::vector<torch::Tensor>& grad_values,
                    torch::Tensor& grad_locations, torch::Tensor& grad_weights) {
  const Dims d = dimsOf(values, locations);
  const float* loc = locations.data_ptr<float>();
  const float* w = weights.data_ptr<float>();
  const float* g = grad_out.data_ptr<float>();
  float* gl = grad_locations.data_ptr<float>();
  float* gw = grad_weights.data_ptr<float>();
  at::parallel_for(0, d.n * d.heads, 1, [&](int64_t begin, int64_t end) {
    for (int64_t nh = begin; nh < end; ++nh) {
      const int64_t n = nh / d.heads, h = nh % d.heads;
      for (int64_t q = 0; q < d.q; ++q) {
        const int64_t nq = n * d.q + q;
        const float* gq = g + (nq * d.heads + h) * d.hd;
        for (int64_t l = 0; l < d.levels; ++l) {
          const auto li = static_cast<std::size_t>(l);
          const int64_t offset = nh * values[li].size(2) * d.hd;
          const float* v = values[li].data_ptr<float>() + offset;
          float* gv = grad_values[li].data_ptr<float>() + offset;
          for (int64_t p = 0; p < d.points; ++p) {
            const int64_t s = (((nq * d.heads + h) * d.levels + l) * d.points + p);
            const Corners<D> c = cornersOf<D, true>(loc + s * D, shapes[li]);
            float sampled_dot = 0.0f;
            float dloc[3] = {0.0f, 0.0f, 0.0f};
            for (int k = 0; k < c.count; ++k) {
              const float* vc = v + c.cell[k] * d.hd;
              float* gvc = gv + c.cell[k] * d.hd;
              float dot = 0.0f;
              const float cw = w[s] * c.weight[k];
              for (int64_t ch = 0; ch < d.hd; ++ch) {
                dot += vc[ch] * gq[ch];
                gvc[ch] += cw * gq[ch];
              }
              sampled_dot += c.weight[k] * dot;
              for (int a = 0; a < D; ++a) dloc[a] += c.slope[k][a] * dot;
            }
            gw[s] = sampled_dot;
            for (int a = 0; a < D; ++a) gl[s * D + a] = w[s] * dloc[a];
          }
        }
      }
    }
  });
}

void checkInputs(const std::vector<torch::Tensor>& values, const LevelShapes& shapes, const torch::Tensor& locations,
                 const torch::Tensor& weights) {
  const int64_t d = locations.size(-1);
  if (values.empty() || values.size() != shapes.size() || locations.dim() != 6 || (d != 2 && d != 3) ||
      locations.size(3) != static_cast<int64_t>(values.size()) || weights.sizes() != locations.sizes().slice(0, 5)) {
    throw std::invalid_argument("fusedDeformableSample: values per level, locations (N, Q, heads, levels, points, 2|3) "
                                "and weights (N, Q, heads, levels, points) needed");
  }
  for (std::size_t l = 0; l < values.size(); ++l) {
    const auto& v = values[l];
    const int64_t cells = shapes[l][0] * shapes[l][1] * shapes[l][2];
    if (v.dim() != 4 || v.size(0) != locations.size(0) || v.size(1) != locations.size(2) || v.size(2) != cells ||
        v.size(3) != values[0].size(3) || !v.is_contiguous() || v.scalar_type() != torch::kFloat32 || !v.device().is_cpu()) {
      throw std::invalid_argument("fusedDeformableSample: level " + std::to_string(l) +
                                  ": values must be contiguous float32 (N, heads, cells, head_dims) on the CPU");
    }
  }
}

class FusedDeformableSampling : public torch::autograd::Function<FusedDeformableSampling> {
 public:
  // `tensors`: the values of every level, then the locations, then the weights (a TensorList, so
  // that autograd tracks each).
  static torch::autograd::variable_list forward(torch::autograd::AutogradContext* ctx, at::TensorList tensors,
                                                const LevelShapes& shapes) {
    std::vector<torch::Tensor> inputs;
    for (const auto& t : tensors) inputs.push_back(t.contiguous());
    const auto weights = inputs.back();
    inputs.pop_back();
    const auto locations = inputs.back();
    inputs.pop_back();
    checkInputs(inputs, shapes, locations, weights);
    auto out = torch::zeros({locations.size(0), locations.size(1), locations.size(2), inputs[0].size(3)}, weights.options());
    if (locations.size(-1) == 3) {
      forwardKernel<3>(inputs, shapes, locations, weights, out);
    } else {
      forwardKernel<2>(inputs, shapes, locations, weights, out);
    }
    ctx->save_for_backward(inputs);
    ctx->saved_data["locations"] = locations;
    ctx->saved_data["weights"] = weights;
    std::vector<int64_t> flat;
    for (const auto& s : shapes) flat.insert(flat.end(), s.begin(), s.end());
    ctx->saved_data["shapes"] = flat;
    return {out.flatten(2)};
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx, torch::autograd::variable_list grads) {
    const auto values = ctx->get_saved_variables();
    const auto locations = ctx->saved_data["locations"].toTensor();
    const auto weights = ctx->saved_data["weights"].toTensor();
    const auto flat = ctx->saved_data["shapes"].toIntVector();
    LevelShapes shapes;
    for (std::size_t i = 0; i + 2 < flat.size(); i += 3) shapes.push_back({flat[i], flat[i + 1], flat[i + 2]});
    const auto grad_out = grads[0].contiguous();
    std::vector<torch::Tensor> grad_values;
    for (const auto& v : values) grad_values.push_back(torch::zeros_like(v));
    auto grad_locations = torch::zeros_like(locations), grad_weights = torch::zeros_like(weights);
    if (locations.size(-1) == 3) {
      backwardKernel<3>(values, shapes, locations, weights, grad_out, grad_values, grad_locations, grad_weights);
    } else {
      backwardKernel<2>(values, shapes, locations, weights, grad_out, grad_values, grad_locations, grad_weights);
    }
    torch::autograd::variable_list out(grad_values.begin(), grad_values.end());
    out.push_back(grad_locations);
    out.push_back(grad_weights);
    out.emplace_back();  // the shapes: no gradient
    return out;
  }
};

}  // namespace

torch::Tensor fusedDeformableSample(const std::vector<torch::Tensor>& values, const LevelShapes& shapes,
                                    const torch::Tensor& locations, const torch::Tensor& weights) {
  std::vector<torch::Tensor> inputs(values.begin(), values.end());
  inputs.push_back(locations);
  inputs.push_back(weights);
  return FusedDeformableSampling::apply(at::TensorList(inputs), shapes)[0];
}

}  // namespace occloop
