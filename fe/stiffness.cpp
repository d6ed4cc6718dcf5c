#include "fe/stiffness.hpp"

#include <Eigen/Core>

#include "fe/error.hpp"

namespace cosim::fe {

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// V0 B^T C B of a uniform-gradient element with the isotropic C of Lame constants
// (lambda, mu): with eps = sym(sum_a u_a (x) b_a) and W = lambda/2 tr(eps)^2 +
// mu eps:eps (Hooke's law, e.g. Hughes, The Finite Element Method, 2000, eq. 2.7.27),
//   K_ab,ij = V0 (lambda b_a,i b_b,j + mu b_a,j b_b,i + mu (b_a . b_b) delta_ij).
// The nodal-pressure tet's deviatoric part is the same with lambda = -2 mu / 3
// (C_dev = 2 mu (I_sym - 1/3 I (x) I)).
void add_isotropic(Triplets& out, const Index* nodes, int npe, const double (*b)[3], double volume, double lambda,
                   double mu) {
  for (int a = 0; a < npe; ++a)
    for (int c = 0; c < npe; ++c) {
      const double dot = b[a][0] * b[c][0] + b[a][1] * b[c][1] + b[a][2] * b[c][2];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const double k = volume * (lambda * b[a][i] * b[c][j] + mu * b[a][j] * b[c][i] + (i == j ? mu * dot : 0.0));
          out.emplace_back(3 * nodes[a] + i, 3 * nodes[c] + j, k);
        }
    }
}

// FB hourglass stiffness: f_a = gamma_a k q with q = sum_b gamma_b x_b per mode and
// direction (fe/solid_elements.hpp), so K_ab = k sum_alpha gamma^alpha_a gamma^alpha_b I3.
// Assumed-strain form at the reference state (F = I, q = 0, so p = q and the b_a . p
// term's derivative vanishes): U = Q^T K Q / 2 with Q = A^T q / 8, hence
// K_ab = sum_{r,t} gamma^r_a gamma^t_b A K_rt A^T / 64, K_rt probed column by column
// from assumed_strain_hourglass_gradient (which is linear in Q).
void add_assumed_strain_hourglass(Triplets& out, const Index* nodes, const Hex8Reference& ref,
                                  const SolidElementConstants& k) {
  double K[12][12];  // (i, r) x (j, t), local axes
  for (int j = 0; j < 3; ++j)
    for (int t = 0; t < 4; ++t) {
      double Q[3][4] = {}, g[3][4];
      Q[j][t] = 1.0;
      assumed_strain_hourglass_gradient(Q, ref.half_length, ref.volume, k, g);
      for (int i = 0; i < 3; ++i)
        for (int r = 0; r < 4; ++r) K[4 * i + r][4 * j + t] = g[i][r];
    }
  double M[4][4][3][3] = {};  // per mode pair, world components
  for (int r = 0; r < 4; ++r)
    for (int t = 0; t < 4; ++t)
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d) {
          double v = 0.0;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) v += ref.axes[i][c] * K[4 * i + r][4 * j + t] * ref.axes[j][d];
          M[r][t][c][d] = v / 64.0;
        }
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b)
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d) {
          double v = 0.0;
          for (int r = 0; r < 4; ++r)
            for (int t = 0; t < 4; ++t) v += ref.gamma[r][a] * ref.gamma[t][b] * M[r][t][c][d];
          if (v != 0.0) out.emplace_back(3 * nodes[a] + c, 3 * nodes[b] + d, v);
        }
}

void add_hourglass(Triplets& out, const Index* nodes, const Hex8Reference& ref, double k) {
  if (k == 0.0) return;
  for (int a = 0; a < 8; ++a)
    for (int c = 0; c < 8; ++c) {
      double s = 0.0;
      for (int m = 0; m < 4; ++m) s += ref.gamma[m][a] * ref.gamma[m][c];
      for (int i = 0; i < 3; ++i) out.emplace_back(3 * nodes[a] + i, 3 * nodes[c] + i, k * s);
    }
}

// Volumetric part of the nodal-pressure tet (Bonet & Burton 1998): the energy
// sum_n V0_n U(J_n), J_n = V_n / V0_n, V_n = sum_{e ∋ n} J_e V0_e / 4, has at J = 1
// (where U' = p = 0, so the second derivative of J_n drops out) the Hessian
//   sum_n kappa V0_n g_n g_n^T,  g_n = dJ_n/dx = (1/V0_n) sum_{e ∋ n} (V0_e / 4) dJ_e/dx,
// and dJ_e/dx_a = grad0 N_a at F = I. Nodal volumes are per block, as in
// Model::compute_internal_forces().
void add_nodal_pressure_volumetric(Triplets& out, const ElementBlock& mb, const Model::BlockData& block,
                                   Index num_nodes) {
  const Index ne = mb.num_elements();
  if (ne == 0) return;
  std::vector<double> v0(num_nodes, 0.0);
  std::vector<Index> offsets(num_nodes + 1, 0);
  for (Index e = 0; e < ne; ++e) {
    const Index* nodes = mb.element_nodes(e);
    for (int a = 0; a < 4; ++a) {
      v0[nodes[a]] += 0.25 * block.tet[e].volume;
      ++offsets[nodes[a] + 1];
    }
  }
  for (Index i = 0; i < num_nodes; ++i) offsets[i + 1] += offsets[i];
  std::vector<Index> patch(offsets.back());
  {
    std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
    for (Index e = 0; e < ne; ++e) {
      const Index* nodes = mb.element_nodes(e);
      for (int a = 0; a < 4; ++a) patch[fill[nodes[a]]++] = e;
    }
  }
  const double kappa = block.constants[0].bulk_modulus;  // one material per block, as the model
  std::vector<int> slot(num_nodes, -1);
  std::vector<Index> patch_nodes;
  std::vector<Eigen::Vector3d> g;
  for (Index n = 0; n < num_nodes; ++n) {
    if (v0[n] <= 0.0) continue;
    patch_nodes.clear();
    g.clear();
    for (Index k = offsets[n]; k < offsets[n + 1]; ++k) {
      const Index e = patch[k];
      const Tet4Reference& ref = block.tet[e];
      const Index* nodes = mb.element_nodes(e);
      const double w = 0.25 * ref.volume / v0[n];
      for (int a = 0; a < 4; ++a) {
        if (slot[nodes[a]] < 0) {
          slot[nodes[a]] = static_cast<int>(patch_nodes.size());
          patch_nodes.push_back(nodes[a]);
          g.emplace_back(Eigen::Vector3d::Zero());
        }
        g[slot[nodes[a]]] += w * Eigen::Vector3d(ref.grad[a][0], ref.grad[a][1], ref.grad[a][2]);
      }
    }
    const double scale = kappa * v0[n];
    for (std::size_t p = 0; p < patch_nodes.size(); ++p)
      for (std::size_t q = 0; q < patch_nodes.size(); ++q)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            out.emplace_back(3 * patch_nodes[p] + i, 3 * patch_nodes[q] + j, scale * g[p][i] * g[q][j]);
    for (Index node : patch_nodes) slot[node] = -1;
  }
}

}  // namespace

Eigen::SparseMatrix<double> assemble_reference_stiffness(const Model& model) {
  const Mesh& mesh = model.mesh();
  const Index n = mesh.num_nodes();
  Triplets triplets;
  std::size_t estimate = 0;
  for (const ElementBlock& mb : mesh.blocks) {
    const std::size_t d = 3 * static_cast<std::size_t>(nodes_per_element(mb.type));
    estimate += static_cast<std::size_t>(mb.num_elements()) * d * d * (mb.type == ElementType::Hex8 ? 2 : 3);
  }
  triplets.reserve(estimate);

  const auto& blocks = model.block_data();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const Model::BlockData& block = blocks[b];
    const ElementBlock& mb = mesh.blocks[b];
    const Index ne = mb.num_elements();
    if (block.type == ElementType::Hex8) {
      for (Index e = 0; e < ne; ++e) {
        const SolidElementConstants& k = block.constants[e];
        const Index* nodes = mb.element_nodes(e);
        add_isotropic(triplets, nodes, 8, block.hex[e].grad, block.hex[e].volume, k.lame_lambda, k.shear_modulus);
        if (k.hourglass_form == HourglassForm::AssumedStrain)
          add_assumed_strain_hourglass(triplets, nodes, block.hex[e], k);
        else
          add_hourglass(triplets, nodes, block.hex[e], k.hourglass_stiffness);
      }
    } else if (block.tet_formulation == TetFormulation::NodalPressure) {
      for (Index e = 0; e < ne; ++e) {
        const SolidElementConstants& k = block.constants[e];
        add_isotropic(triplets, mb.element_nodes(e), 4, block.tet[e].grad, block.tet[e].volume,
                      -2.0 * k.shear_modulus / 3.0, k.shear_modulus);
      }
      add_nodal_pressure_volumetric(triplets, mb, block, n);
    } else {
      for (Index e = 0; e < ne; ++e) {
        const SolidElementConstants& k = block.constants[e];
        add_isotropic(triplets, mb.element_nodes(e), 4, block.tet[e].grad, block.tet[e].volume, k.lame_lambda,
                      k.shear_modulus);
      }
    }
  }
  Eigen::SparseMatrix<double> K(3 * static_cast<Eigen::Index>(n), 3 * static_cast<Eigen::Index>(n));
  K.setFromTriplets(triplets.begin(), triplets.end());  // sums duplicates
  K.makeCompressed();
  return K;
}

std::vector<double> lumped_mass_vector(const Model& model) {
  const std::vector<double>& m = model.nodal_mass();
  std::vector<double> out(3 * m.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    // Model::initialize() guarantees m > 0 for every node; zero means not initialised.
    if (!(m[i] > 0.0))
      throw InvalidParameter("model", "initialize() must be called before taking the lumped mass (node " +
                                          std::to_string(i) + " has mass " + std::to_string(m[i]) + " kg)");
    out[3 * i] = out[3 * i + 1] = out[3 * i + 2] = m[i];
  }
  return out;
}

}  // namespace cosim::fe
