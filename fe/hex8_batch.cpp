// Packing of the batched hex8 kernel's data and the choice of its instruction-set
// variant (fe/hex8_batch.hpp).
#include "fe/hex8_batch.hpp"

#include <stdexcept>

#include "fe/solid_elements.hpp"

namespace cosim::fe {

const char* to_string(Hex8BatchIsa isa) { return isa == Hex8BatchIsa::Avx2 ? "avx2" : "portable"; }

bool hex8_batch_isa_available(Hex8BatchIsa isa) {
  if (isa == Hex8BatchIsa::Portable) return true;
#if defined(COSIM_HEX8_BATCH_AVX2)
  static const bool cpu_has_avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return cpu_has_avx2;
#else
  return false;
#endif
}

Hex8BatchIsa best_hex8_batch_isa() {
  static const Hex8BatchIsa best =
      hex8_batch_isa_available(Hex8BatchIsa::Avx2) ? Hex8BatchIsa::Avx2 : Hex8BatchIsa::Portable;
  return best;
}

bool hex8_batch_covers(MaterialModel model, bool has_prony_series) {
  return !has_prony_series && (model == MaterialModel::NeoHookean || model == MaterialModel::LinearElastic);
}

Hex8BatchKernel hex8_batch_kernel(MaterialModel model, HourglassForm form, Hex8BatchIsa isa) {
  if (!hex8_batch_covers(model, false) || !hex8_batch_isa_available(isa)) return nullptr;
  static const detail::Hex8BatchKernelTable portable = detail::hex8_batch_kernels_portable();
#if defined(COSIM_HEX8_BATCH_AVX2)
  static const detail::Hex8BatchKernelTable avx2 = detail::hex8_batch_kernels_avx2();
  const detail::Hex8BatchKernelTable& table = isa == Hex8BatchIsa::Avx2 ? avx2 : portable;
#else
  const detail::Hex8BatchKernelTable& table = portable;
#endif
  const int law = model == MaterialModel::LinearElastic ? 1 : 0;
  const int hourglass = form == HourglassForm::FlanaganBelytschko ? 1 : 0;
  return table.kernel[law][hourglass];
}

void pack_hex8_batch(const Hex8Reference* const refs[], const SolidElementConstants* const constants[],
                     const std::int32_t* const nodes[], int count, Hex8Batch& out) {
  if (count < 1 || count > kHex8BatchLanes) throw std::invalid_argument("pack_hex8_batch: count must be in [1, 4]");
  out = Hex8Batch{};
  bool any_damping = false;
  for (int l = 0; l < kHex8BatchLanes; ++l) {
    const int e = l < count ? l : count - 1;  // padded lanes repeat the last element
    const Hex8Reference& r = *refs[e];
    const SolidElementConstants& k = *constants[e];
    if (k.beta != constants[0]->beta) throw std::invalid_argument("pack_hex8_batch: beta differs between lanes");
    for (int a = 0; a < 8; ++a) {
      out.node[a][l] = nodes[e][a];
      for (int j = 0; j < 3; ++j) out.grad[a][j][l] = r.grad4[a][j];
      for (int m = 0; m < 4; ++m) out.gamma[a][m][l] = r.gamma_t[a][m];
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) out.axes[i][j][l] = r.axes[i][j];
      out.inverse_half_length[i][l] = 1.0 / r.half_length[i];
      // assumed_strain_hourglass_gradient's trilinear term, its Q-independent factor.
      double shear = 0.0;
      for (int m = 0; m < 3; ++m)
        if (m != i) shear += 1.0 / (r.half_length[m] * r.half_length[m]);
      out.trilinear_coefficient[i][l] =
          r.volume / 9.0 *
          (k.hourglass_youngs / (r.half_length[i] * r.half_length[i]) + 0.5 * k.hourglass_two_mu * shear);
    }
    out.volume[l] = r.volume;
    out.shear_modulus[l] = k.shear_modulus;
    out.bulk_modulus[l] = k.bulk_modulus;
    out.lame_lambda[l] = k.lame_lambda;
    out.wave_speed[l] = k.wave_speed;
    out.density[l] = k.density;
    out.bulk_quadratic[l] = k.bulk.quadratic;
    out.bulk_linear[l] = k.bulk.linear;
    out.hourglass_stiffness[l] = k.hourglass_stiffness;
    out.hourglass_damping[l] = k.hourglass_damping;
    out.hourglass_plane[l] = k.hourglass_plane;
    out.hourglass_poisson[l] = k.hourglass_poisson;
    out.hourglass_two_mu[l] = k.hourglass_two_mu;
    out.beta[l] = k.beta;
    any_damping = any_damping || k.hourglass_damping != 0.0;
  }
  out.has_beta = constants[0]->beta != 0.0 ? 1.0 : 0.0;
  out.has_hourglass_damping = any_damping ? 1.0 : 0.0;
}

}  // namespace cosim::fe
