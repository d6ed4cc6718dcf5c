// Model's element loop for blocks on the batched hex8 kernel (fe/hex8_batch.hpp);
// the scalar loop is Model::element_loop in fe/model.cpp.
#include <omp.h>
#include <algorithm>
#include <limits>

#include "fe/error.hpp"
#include "fe/model.hpp"

namespace cosim::fe {

void Model::batched_hex_loop(BlockData& block) {
  // As element_loop<8>, batch by batch: lane l of batch k is element 4 k + l, and
  // every per-element output (forces, energies, powers, von Mises, stable step) is
  // used in element order, so the sums are the scalar loop's.
  const std::size_t b = static_cast<std::size_t>(&block - block_data_.data());
  const ElementBlock& mb = mesh_.blocks[b];
  constexpr int lanes = kHex8BatchLanes;
  const Index ne = mb.num_elements();
  const Index num_batches = static_cast<Index>(block.hex_batches.size());
  Index failed = std::numeric_limits<Index>::max();
  double failed_jacobian = 0.0;
  double min_step = std::numeric_limits<double>::infinity();

  // Runs the kernel on batch k (it gathers its nodes itself; padded lanes repeat the
  // last element); returns the number of real lanes.
  const Hex8BatchNodes nodal{{x_[0].data(), x_[1].data(), x_[2].data()}, {v_[0].data(), v_[1].data(), v_[2].data()}};
  auto evaluate = [&](Index k, Hex8BatchResult& r) {
    block.hex_batch_kernel(block.hex_batches[static_cast<std::size_t>(k)], nodal, r);
    return static_cast<int>(std::min<Index>(lanes, ne - k * lanes));
  };

  if (options_.threads == 1 || serial_loops_) {
    for (Index k = 0; k < num_batches && failed == std::numeric_limits<Index>::max(); ++k) {
      Hex8BatchResult r;
      const int count = evaluate(k, r);
      for (int l = 0; l < count; ++l) {
        const Index e = k * lanes + l;
        if (!(r.jacobian[l] > 0.0)) {
          failed = e;
          failed_jacobian = r.jacobian[l];
          break;
        }
        const Index* nodes = mb.element_nodes(e);
        for (int a = 0; a < 8; ++a)
          for (int c = 0; c < 3; ++c) f_int_[c][nodes[a]] += r.force[c][a][l];
        elastic_energy_ += r.elastic_energy[l];
        hourglass_stored_ += r.hourglass_energy[l];
        viscous_power_ += r.viscous_power[l];
        hourglass_power_ += r.hourglass_power[l];
        elem_von_mises_[block.first_element + e] = r.von_mises_squared[l];
        elem_stable_step_[block.first_element + e] = r.stable_step[l];
        min_step = std::min(min_step, r.stable_step[l]);
      }
    }
  } else {
    // Threads split at batch boundaries; per-corner forces and per-element scalars as
    // in element_loop, summed afterwards in element order (bitwise the serial result).
    const std::size_t corner0 = first_corner_of_block(b);
    std::vector<double>& scalars = element_scalars_;
    scalars.resize(static_cast<std::size_t>(ne) * 4);
#pragma omp parallel for schedule(static) num_threads(options_.threads) reduction(min : min_step, failed)
    for (Index k = 0; k < num_batches; ++k) {
      Hex8BatchResult r;
      const int count = evaluate(k, r);
      for (int l = 0; l < count; ++l) {
        const Index e = k * lanes + l;
        if (!(r.jacobian[l] > 0.0)) {
          failed = std::min(failed, e);
          continue;
        }
        double* out = corner_force_.data() + (corner0 + static_cast<std::size_t>(e) * 8) * 3;
        for (int a = 0; a < 8; ++a)
          for (int c = 0; c < 3; ++c) out[a * 3 + c] = r.force[c][a][l];
        double* s = scalars.data() + static_cast<std::size_t>(e) * 4;
        s[0] = r.elastic_energy[l];
        s[1] = r.hourglass_energy[l];
        s[2] = r.viscous_power[l];
        s[3] = r.hourglass_power[l];
        elem_von_mises_[block.first_element + e] = r.von_mises_squared[l];
        elem_stable_step_[block.first_element + e] = r.stable_step[l];
        min_step = std::min(min_step, r.stable_step[l]);
      }
    }
    if (failed == std::numeric_limits<Index>::max()) {
      add_element_scalars(ne);
    } else {
      Hex8BatchResult r;
      evaluate(failed / lanes, r);
      failed_jacobian = r.jacobian[failed % lanes];
    }
  }
  if (failed != std::numeric_limits<Index>::max())
    throw InvertedElementError(block.first_element + failed, step_count_, time_, failed_jacobian, options_.name);
  element_min_step_ = std::min(element_min_step_, min_step);
}

}  // namespace cosim::fe
