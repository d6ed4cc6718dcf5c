// The batched hex8 kernel built for the baseline instruction set (on x86-64 the build
// compiles this file with -mno-avx: SSE2 pairs or scalar code), for CPUs without
// AVX2 and FMA. Same source as the AVX2 variant: fe/hex8_batch_kernel.hpp.
#include "fe/hex8_batch_kernel.hpp"

namespace cosim::fe::detail {

Hex8BatchKernelTable hex8_batch_kernels_portable() { return make_hex8_batch_kernel_table(); }

}  // namespace cosim::fe::detail
