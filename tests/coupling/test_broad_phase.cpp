// Broad phase: the FCL tree search finds exactly the pairs that brute-force box overlap
// finds, over many random configurations and after moves (refit); patches partition
// the boundary; the result is sorted, unique and repeatable.
#include "coupling/broad_phase.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <set>

#include "fe/mesh_generators.hpp"

using namespace cosim;
using namespace cosim::coupling;

namespace {

struct RandomSurface {
  fe::Mesh mesh;
  fe::BoundarySurface surface;
  std::array<std::vector<double>, 3> x;
};

RandomSurface random_surface(std::mt19937& rng) {
  std::uniform_real_distribution<double> size(0.01, 0.05), pos(0.0, 0.1);
  std::uniform_int_distribution<int> divisions(1, 5);
  fe::BoxMeshSpec spec;
  spec.lx = size(rng);
  spec.ly = size(rng);
  spec.lz = size(rng);
  spec.nx = divisions(rng);
  spec.ny = divisions(rng);
  spec.nz = divisions(rng);
  spec.origin = {pos(rng), pos(rng), pos(rng)};
  RandomSurface s;
  s.mesh = fe::make_box_mesh(spec);
  s.surface = fe::extract_boundary(s.mesh);
  s.x = {s.mesh.x, s.mesh.y, s.mesh.z};
  return s;
}

// Rigid translation plus node jitter (a deformation), in place.
void move(std::array<std::vector<double>, 3>& x, std::mt19937& rng, double shift, double jitter) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 t(shift * u(rng), shift * u(rng), shift * u(rng));
  for (std::size_t i = 0; i < x[0].size(); ++i)
    for (int c = 0; c < 3; ++c) x[c][i] += t[c] + jitter * u(rng);
}

Aabb random_box(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(0.0, 0.12), size(0.002, 0.04);
  Aabb b;
  b.lower = Vec3(pos(rng), pos(rng), pos(rng));
  b.upper = b.lower + Vec3(size(rng), size(rng), size(rng));
  return b;
}

unsigned base_seed() {
  const char* env = std::getenv("COSIM_TEST_SEED");
  return env ? static_cast<unsigned>(std::strtoul(env, nullptr, 10)) : 20240611u;
}

}  // namespace

// 60 random scenes of 2-4 deformable surfaces and 1-3 rigid boxes with random
// interaction lists and patch sizes, each refit after 5 random moves: the FCL result
// equals the brute-force overlap set every time (so no pair is ever missed).
// Reproduce a failure with COSIM_TEST_SEED=<printed base seed>.
TEST(BroadPhase, FindsExactlyTheBruteForcePairsOverRandomScenesAndMoves) {
  const unsigned seed0 = base_seed();
  std::size_t total_pairs = 0;
  for (unsigned trial = 0; trial < 60; ++trial) {
    const unsigned seed = seed0 + trial;
    SCOPED_TRACE("seed " + std::to_string(seed) + " (base seed " + std::to_string(seed0) + ", trial " +
                 std::to_string(trial) + ")");
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> n_surf(2, 4), n_rigid(1, 3), patch(1, 32);
    std::vector<RandomSurface> surfaces(n_surf(rng));
    for (auto& s : surfaces) s = random_surface(rng);
    const int nr = n_rigid(rng);
    BroadPhase broad;
    std::vector<double> margin;
    for (auto& s : surfaces) {
      broad.add_surface(s.surface, s.x, patch(rng));
      margin.push_back(std::uniform_real_distribution<double>(0.0, 0.003)(rng));
    }
    for (int r = 0; r < nr; ++r) broad.add_box();
    const int nb = broad.num_bodies();
    std::bernoulli_distribution keep(0.7);
    int interactions = 0;
    for (int a = 0; a < nb; ++a)
      for (int b = a + 1; b < nb; ++b)
        if (keep(rng) && (broad.is_surface(a) || broad.is_surface(b))) {
          broad.add_interaction(a, b);
          ++interactions;
        }
    if (interactions == 0) broad.add_interaction(0, 1);
    for (int move_count = 0; move_count <= 5; ++move_count) {
      SCOPED_TRACE("after move " + std::to_string(move_count));
      if (move_count > 0)
        for (auto& s : surfaces) move(s.x, rng, 0.02, 0.002);
      for (std::size_t k = 0; k < surfaces.size(); ++k)
        broad.update_surface(static_cast<int>(k), surfaces[k].x, margin[k]);
      for (int r = 0; r < nr; ++r) broad.update_box(static_cast<int>(surfaces.size()) + r, random_box(rng));
      const std::vector<CandidatePair> fcl = broad.find_pairs();
      const std::vector<CandidatePair> brute = broad.brute_force_pairs();
      ASSERT_EQ(fcl.size(), brute.size());
      for (std::size_t i = 0; i < fcl.size(); ++i) {
        ASSERT_EQ(fcl[i], brute[i]) << "pair " << i << ": (" << brute[i].body_a << "," << brute[i].patch_a << ")-("
                                    << brute[i].body_b << "," << brute[i].patch_b << ")";
      }
      total_pairs += fcl.size();
    }
  }
  EXPECT_GT(total_pairs, 1000u) << "the random scenes should overlap often enough to test something";
}

// Patches partition the faces; each patch's nodes are exactly its faces' nodes; the
// box encloses them with the margin.
TEST(BroadPhase, PatchesPartitionTheBoundaryAndBoxesEncloseTheirNodes) {
  fe::BoxMeshSpec spec;
  spec.lx = 0.04;
  spec.ly = 0.04;
  spec.lz = 0.01;
  spec.nx = 16;
  spec.ny = 16;
  spec.nz = 4;
  const fe::Mesh mesh = fe::make_box_mesh(spec);
  const fe::BoundarySurface surface = fe::extract_boundary(mesh);
  const std::array<std::vector<double>, 3> x{mesh.x, mesh.y, mesh.z};
  BroadPhase broad;
  const int body = broad.add_surface(surface, x, 16);
  const double margin = 1e-3;
  broad.update_surface(body, x, margin);
  std::vector<int> seen(surface.faces.size(), 0);
  for (const SurfacePatch& p : broad.patches(body)) {
    EXPECT_LE(p.faces.size(), 16u);
    std::set<fe::Index> nodes;
    for (std::int32_t f : p.faces) {
      ++seen[f];
      for (int a = 0; a < surface.faces[f].num_nodes; ++a) nodes.insert(surface.faces[f].nodes[a]);
    }
    EXPECT_EQ(std::vector<fe::Index>(nodes.begin(), nodes.end()), p.nodes);
    for (fe::Index n : p.nodes) {
      const Vec3 q(x[0][n], x[1][n], x[2][n]);
      Aabb shrunk = p.box;
      shrunk.inflate(-margin * (1 - 1e-9));
      EXPECT_TRUE(shrunk.contains(q));
    }
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  // Morton ordering keeps patches compact: on average a patch box spans well under
  // a third of the body's longest side (a random grouping would span nearly all of it).
  double mean_extent = 0.0;
  for (const SurfacePatch& p : broad.patches(body))
    mean_extent += ((p.box.upper - p.box.lower).array() - 2 * margin).maxCoeff() / broad.patches(body).size();
  EXPECT_LT(mean_extent, 0.04 / 3) << "mean patch extent " << mean_extent << " m";
}

// Pairs are sorted, unique, never within one body, and repeat exactly on a rebuilt
// broad phase.
TEST(BroadPhase, PairsAreSortedUniqueAndRepeatable) {
  std::mt19937 rng(7);
  std::vector<RandomSurface> surfaces(3);
  for (auto& s : surfaces) s = random_surface(rng);
  auto run = [&] {
    BroadPhase broad;
    for (auto& s : surfaces) broad.add_surface(s.surface, s.x, 8);
    broad.add_interaction(0, 1);
    broad.add_interaction(1, 2);
    broad.add_interaction(0, 2);
    for (int k = 0; k < 3; ++k) broad.update_surface(k, surfaces[k].x, 0.05);  // large margin: many pairs
    return broad.find_pairs();
  };
  const auto first = run(), second = run();
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first, second);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_LT(first[i].body_a, first[i].body_b);
    if (i > 0) {
      EXPECT_LT(first[i - 1], first[i]);
    }
  }
}

TEST(BroadPhase, RejectsInvalidInput) {
  BroadPhase broad;
  EXPECT_THROW(broad.add_surface(fe::BoundarySurface{}, {}, 16), std::invalid_argument);
  const int box = broad.add_box();
  EXPECT_THROW(broad.add_interaction(box, box), std::invalid_argument);
  EXPECT_THROW(broad.add_interaction(box, 5), std::out_of_range);
  EXPECT_THROW(broad.update_box(box, Aabb{}), std::invalid_argument);  // empty box
}
