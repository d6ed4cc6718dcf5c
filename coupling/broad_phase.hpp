#pragma once
// Broad phase of the contact search: FE boundary surfaces are split into patches of a
// few tens of faces (consecutive in Morton order of their reference centroids, so a
// patch is spatially compact), each with an axis-aligned box refit every step from
// the current node positions plus a margin; rigid bodies enter as one box each. One
// FCL dynamic AABB tree (fcl::DynamicAABBTreeCollisionManagerd, FCL 0.7) per body;
// for each interacting body pair the two trees are traversed against each other and
// the callback only collects (patch, patch) / (patch, rigid) candidates. FCL's
// traversal order is not a contract, so the candidates are sorted and deduplicated
// before use: the result is deterministic.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "coupling/rigid_interface.hpp"
#include "fe/mesh.hpp"

namespace cosim::coupling {

// One group of boundary faces of a surface body.
struct SurfacePatch {
  std::vector<std::int32_t> faces;  // indices into BoundarySurface::faces, ascending
  std::vector<fe::Index> nodes;     // sorted unique mesh node indices of those faces
  Aabb box;                         // current box including the margin
};

// A candidate: patch `patch_a` of body `body_a` against patch `patch_b` of body
// `body_b` (patch 0 for a box body), body_a < body_b. Ordered lexicographically.
struct CandidatePair {
  std::int32_t body_a = 0, patch_a = 0, body_b = 0, patch_b = 0;
  friend auto operator<=>(const CandidatePair&, const CandidatePair&) = default;
};

class BroadPhase {
 public:
  BroadPhase();
  ~BroadPhase();
  BroadPhase(const BroadPhase&) = delete;
  BroadPhase& operator=(const BroadPhase&) = delete;

  // Adds a surface body; patches are built from the faces' centroids at `positions`
  // (structure of arrays, e.g. fe::Model::positions()). Returns the body id.
  // Throws std::invalid_argument for an empty surface or faces_per_patch < 1.
  int add_surface(const fe::BoundarySurface& surface, const std::array<std::vector<double>, 3>& positions,
                  int faces_per_patch = 16);
  // Adds a body represented by a single box (a rigid body). Returns the body id.
  int add_box();
  // Declares that bodies a and b may touch (order irrelevant; a != b).
  void add_interaction(int body_a, int body_b);

  // Refits the patch boxes of a surface body from current positions, inflated by
  // `margin` (m).
  void update_surface(int body, const std::array<std::vector<double>, 3>& positions, double margin);
  void update_box(int body, const Aabb& box);

  // Candidate pairs of the declared interactions, sorted and unique.
  const std::vector<CandidatePair>& find_pairs();
  // The same by testing every pair of boxes (for verification).
  std::vector<CandidatePair> brute_force_pairs() const;

  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  bool is_surface(int body) const;
  const std::vector<SurfacePatch>& patches(int body) const;
  const Aabb& box(int body, int patch) const;

 private:
  struct Body {
    bool surface = false;
    std::vector<SurfacePatch> patches;  // one patch without faces for a box body
    int first_object = 0;               // index of patch 0's FCL object
  };
  struct Fcl;  // FCL objects and managers (kept out of this header)
  Body& body_at(int body);
  const Body& body_at(int body) const;

  std::vector<Body> bodies_;
  std::vector<std::pair<int, int>> interactions_;
  std::vector<CandidatePair> pairs_;
  std::unique_ptr<Fcl> fcl_;
};

}  // namespace cosim::coupling
