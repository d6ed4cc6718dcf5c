// The batched hex8 kernel built with -mavx2 -mfma (fe/CMakeLists.txt): one 256-bit
// register per lane vector. Chosen at run time only on CPUs that have both
// (best_hex8_batch_isa). Same source as the portable variant: fe/hex8_batch_kernel.hpp.
#include "fe/hex8_batch_kernel.hpp"

#if !defined(__AVX2__) || !defined(__FMA__)
#error "fe/hex8_batch_avx2.cpp must be compiled with -mavx2 -mfma"
#endif

namespace cosim::fe::detail {

Hex8BatchKernelTable hex8_batch_kernels_avx2() { return make_hex8_batch_kernel_table(); }

}  // namespace cosim::fe::detail
