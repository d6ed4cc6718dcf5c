#pragma once
// Batched hex8 internal force: four elements at once, one element per SIMD lane.
//
// The formulation is exactly that of hex8_internal_force (fe/solid_elements.hpp):
// one-point total-Lagrangian hexahedron with the mean gradient of Flanagan &
// Belytschko (1981, IJNME 17:679), the FB hourglass vectors and either the
// assumed-strain stabilisation (after Belytschko & Bindeman 1993, CMAME 105:225) or
// the FB spring, bulk viscosity and Rayleigh beta damping. That scalar kernel is the
// reference; this one reproduces it to round-off (tests/fe/test_hex8_batch.cpp).
//
// Why a second kernel: the scalar kernel's small 3x3 algebra leaves most of a 256-bit
// unit idle. Here the layout is LULESH-style gather -> kernel -> scatter, but with the
// lanes = elements: every quantity of the element (F, tau, the hourglass amplitudes)
// is a 4-wide vector holding the same quantity of four consecutive elements, so each
// arithmetic operation does four elements' worth of work and no lane shuffles are
// needed. Reference data and constants are packed once per batch (Hex8Batch) in that
// lane-major layout; nodal data are gathered per step into x[c][a][lane].
//
// Scope: Neo-Hookean and linear-elastic laws, both hourglass forms, with or without
// beta damping and hourglass viscosity; no Prony series (those blocks, Mooney-Rivlin
// and tets keep the scalar path; see hex8_batch_covers).
//
// The kernel source (fe/hex8_batch_kernel.hpp) is written once over a lane type and
// compiled twice: an AVX2+FMA variant and a portable one (plain SSE2 on x86); the
// variant is chosen at run time from the CPU (best_hex8_batch_isa). This header is
// kept free of Eigen and inline code so that the variant translation units, built
// with other instruction-set flags, share no inline function with the rest of the
// program (the linker could otherwise keep an AVX2 copy for everyone).
#include <cstdint>

namespace cosim::fe {

enum class MaterialModel;
enum class HourglassForm;
struct Hex8Reference;
struct SolidElementConstants;

inline constexpr int kHex8BatchLanes = 4;

// Reference data and constants of four elements, value[...][lane]. Every member is a
// multiple of 32 bytes, so each lane row is 32-byte aligned.
struct alignas(32) Hex8Batch {
  double grad[8][3][4];              // b_a, component j (1/m)
  double gamma[8][4][4];             // FB hourglass vector gamma^m_a (-)
  double axes[3][3][4];              // assumed strain: unit local axis i, component j
  double inverse_half_length[3][4];  // 1 / a_i (1/m)
  // Assumed strain, trilinear mode: dU/dQ[i][3] = coefficient_i Q[i][3] with
  // coefficient_i = V0/9 (E / a_i^2 + mu sum_{m != i} 1 / a_m^2), E and mu already
  // times the stiffness coefficient (assumed_strain_hourglass_gradient).
  double trilinear_coefficient[3][4];
  double volume[4];  // V0 (m^3)
  double shear_modulus[4], bulk_modulus[4], lame_lambda[4];
  double wave_speed[4], density[4];                                      // after mass scaling (m/s, kg/m^3)
  double bulk_quadratic[4], bulk_linear[4];                              // C0, C1
  double hourglass_stiffness[4];                                         // FB spring k (N/m)
  double hourglass_damping[4];                                           // viscous form d (N s/m)
  double hourglass_plane[4], hourglass_poisson[4], hourglass_two_mu[4];  // assumed strain
  double beta[4];                                                        // Rayleigh beta (s), the same in every lane
  std::int32_t node[8][4];  // the elements' node indices (the kernel gathers them)
  // Batch-wide switches (the same in every lane, or "any lane"): padded to 32 bytes.
  double has_beta;               // beta != 0 (1 or 0)
  double has_hourglass_damping;  // some lane has d != 0 (1 or 0)
  double padding[2];
};

// The kernel's outputs per lane, as SolidElementResult's. A lane whose jacobian is
// <= 0 (or NaN) is inverted: its other outputs are meaningless.
struct alignas(32) Hex8BatchResult {
  double force[3][8][4];  // f_int[c][a][lane] (N)
  double elastic_energy[4], hourglass_energy[4], viscous_power[4], hourglass_power[4];
  double stable_step[4], jacobian[4], von_mises_squared[4], pressure[4];
};

// Nodal positions and velocities, structure-of-arrays x[c][node] (the model's own
// arrays): the kernel gathers its four elements' nodes itself, straight into lane
// vectors, which spares a round trip through memory in another layout.
struct Hex8BatchNodes {
  const double* x[3];
  const double* v[3];
};
using Hex8BatchKernel = void (*)(const Hex8Batch& batch, const Hex8BatchNodes& nodes, Hex8BatchResult& out);

enum class Hex8BatchIsa { Portable, Avx2 };
const char* to_string(Hex8BatchIsa isa);  // "portable" | "avx2"
// Whether this build has the variant and this CPU runs it (Portable: always).
bool hex8_batch_isa_available(Hex8BatchIsa isa);
// Avx2 where available, else Portable (decided once, from the CPU).
Hex8BatchIsa best_hex8_batch_isa();

// Whether the batched kernel reproduces hex8_internal_force<model> for a block:
// Neo-Hookean or linear elastic, without a Prony series.
bool hex8_batch_covers(MaterialModel model, bool has_prony_series);
// The kernel for a covered law and hourglass form; nullptr if not covered.
Hex8BatchKernel hex8_batch_kernel(MaterialModel model, HourglassForm form, Hex8BatchIsa isa = best_hex8_batch_isa());

// Packs the reference data, constants and node indices (8 per element) of up to
// four elements into `out` (count < 4: the last element is repeated into the padded
// lanes, whose outputs the caller discards). All elements must share beta (the
// model's).
void pack_hex8_batch(const Hex8Reference* const refs[], const SolidElementConstants* const constants[],
                     const std::int32_t* const nodes[], int count, Hex8Batch& out);

namespace detail {
// The kernels of one instruction-set variant, [law][form] with law 0 = Neo-Hookean,
// 1 = linear elastic and form 0 = assumed strain, 1 = Flanagan-Belytschko.
struct Hex8BatchKernelTable {
  Hex8BatchKernel kernel[2][2];
};
Hex8BatchKernelTable hex8_batch_kernels_portable();
Hex8BatchKernelTable hex8_batch_kernels_avx2();  // defined only where the build has the variant
}  // namespace detail

}  // namespace cosim::fe
