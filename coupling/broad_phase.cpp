#include "coupling/broad_phase.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision_object.h>
#include <algorithm>
#include <stdexcept>
#include <string>

namespace cosim::coupling {

namespace {

// A collision object whose world box is set directly (FCL computes it from the
// geometry otherwise; `aabb` is a protected member of fcl::CollisionObject).
class BoxObject final : public fcl::CollisionObjectd {
 public:
  explicit BoxObject(const std::shared_ptr<fcl::CollisionGeometryd>& geometry) : fcl::CollisionObjectd(geometry) {}
  void set_box(const Aabb& box) {
    aabb.min_ = box.lower;
    aabb.max_ = box.upper;
  }
};

// 3 x 21-bit Morton code (bit interleaving, Morton 1966) of a point in [0, 1]^3.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
std::uint64_t morton_code(const Vec3& unit) {
  std::uint64_t code = 0;
  for (int c = 0; c < 3; ++c) {
    const double q = std::clamp(unit[c], 0.0, 1.0) * double((1u << 21) - 1);
    code |= spread_bits(static_cast<std::uint64_t>(q)) << c;
  }
  return code;
}

struct CollectData {
  const std::vector<std::pair<int, int>>* owner;  // object -> (body, patch)
  std::vector<CandidatePair>* out;
};

bool collect(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* d = static_cast<CollectData*>(data);
  const auto [b1, p1] = (*d->owner)[reinterpret_cast<std::uintptr_t>(o1->getUserData())];
  const auto [b2, p2] = (*d->owner)[reinterpret_cast<std::uintptr_t>(o2->getUserData())];
  if (b1 == b2) return false;  // never within one body
  CandidatePair pair = b1 < b2 ? CandidatePair{b1, p1, b2, p2} : CandidatePair{b2, p2, b1, p1};
  d->out->push_back(pair);
  return false;  // false: keep traversing
}

}  // namespace

struct BroadPhase::Fcl {
  std::shared_ptr<fcl::CollisionGeometryd> geometry = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
  std::vector<std::unique_ptr<BoxObject>> objects;
  std::vector<std::pair<int, int>> owner;                                        // object index -> (body, patch)
  std::vector<std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd>> managers;  // per body
};

BroadPhase::BroadPhase() : fcl_(std::make_unique<Fcl>()) {}
BroadPhase::~BroadPhase() = default;

BroadPhase::Body& BroadPhase::body_at(int body) {
  if (body < 0 || body >= num_bodies())
    throw std::out_of_range("broad phase: body " + std::to_string(body) + " of " + std::to_string(num_bodies()));
  return bodies_[body];
}
const BroadPhase::Body& BroadPhase::body_at(int body) const { return const_cast<BroadPhase*>(this)->body_at(body); }

bool BroadPhase::is_surface(int body) const { return body_at(body).surface; }
const std::vector<SurfacePatch>& BroadPhase::patches(int body) const { return body_at(body).patches; }
const Aabb& BroadPhase::box(int body, int patch) const {
  const Body& b = body_at(body);
  if (patch < 0 || patch >= static_cast<int>(b.patches.size()))
    throw std::out_of_range("broad phase: patch " + std::to_string(patch) + " of body " + std::to_string(body));
  return b.patches[patch].box;
}

int BroadPhase::add_surface(const fe::BoundarySurface& surface, const std::array<std::vector<double>, 3>& x,
                            int faces_per_patch) {
  if (surface.faces.empty()) throw std::invalid_argument("broad phase: surface body without faces");
  if (faces_per_patch < 1) throw std::invalid_argument("broad phase: faces_per_patch must be >= 1");
  const std::size_t nf = surface.faces.size();
  std::vector<Vec3> centroid(nf);
  Aabb bounds;
  for (std::size_t f = 0; f < nf; ++f) {
    const fe::BoundaryFace& face = surface.faces[f];
    Vec3 c = Vec3::Zero();
    for (int a = 0; a < face.num_nodes; ++a) {
      const fe::Index n = face.nodes[a];
      c += Vec3(x[0][n], x[1][n], x[2][n]);
    }
    centroid[f] = c / face.num_nodes;
    bounds.expand(centroid[f]);
  }
  // Isotropic scaling (one cube around all centroids) keeps patches round.
  const double extent = std::max((bounds.upper - bounds.lower).maxCoeff(), 1e-300);
  std::vector<std::pair<std::uint64_t, std::int32_t>> order(nf);
  for (std::size_t f = 0; f < nf; ++f)
    order[f] = {morton_code((centroid[f] - bounds.lower) / extent), static_cast<std::int32_t>(f)};
  std::sort(order.begin(), order.end());

  Body body;
  body.surface = true;
  for (std::size_t start = 0; start < nf; start += faces_per_patch) {
    SurfacePatch patch;
    const std::size_t end = std::min(nf, start + faces_per_patch);
    for (std::size_t k = start; k < end; ++k) patch.faces.push_back(order[k].second);
    std::sort(patch.faces.begin(), patch.faces.end());
    for (std::int32_t f : patch.faces)
      for (int a = 0; a < surface.faces[f].num_nodes; ++a) patch.nodes.push_back(surface.faces[f].nodes[a]);
    std::sort(patch.nodes.begin(), patch.nodes.end());
    patch.nodes.erase(std::unique(patch.nodes.begin(), patch.nodes.end()), patch.nodes.end());
    body.patches.push_back(std::move(patch));
  }
  bodies_.push_back(std::move(body));
  const int id = num_bodies() - 1;

  // FCL objects and this body's tree.
  Body& b = bodies_.back();
  b.first_object = static_cast<int>(fcl_->objects.size());
  std::vector<fcl::CollisionObjectd*> registered;
  for (std::size_t p = 0; p < b.patches.size(); ++p) {
    auto object = std::make_unique<BoxObject>(fcl_->geometry);
    object->setUserData(reinterpret_cast<void*>(static_cast<std::uintptr_t>(fcl_->objects.size())));
    fcl_->owner.emplace_back(id, static_cast<int>(p));
    registered.push_back(object.get());
    fcl_->objects.push_back(std::move(object));
  }
  fcl_->managers.push_back(std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>());
  update_surface(id, x, 0.0);
  fcl_->managers.back()->registerObjects(registered);
  fcl_->managers.back()->setup();
  return id;
}

int BroadPhase::add_box() {
  Body body;
  body.patches.resize(1);
  body.patches[0].box.lower = body.patches[0].box.upper = Vec3::Zero();
  body.first_object = static_cast<int>(fcl_->objects.size());
  bodies_.push_back(std::move(body));
  const int id = num_bodies() - 1;
  auto object = std::make_unique<BoxObject>(fcl_->geometry);
  object->setUserData(reinterpret_cast<void*>(static_cast<std::uintptr_t>(fcl_->objects.size())));
  object->set_box(bodies_.back().patches[0].box);
  fcl_->owner.emplace_back(id, 0);
  fcl_->managers.push_back(std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>());
  fcl_->managers.back()->registerObject(object.get());
  fcl_->managers.back()->setup();
  fcl_->objects.push_back(std::move(object));
  return id;
}

void BroadPhase::add_interaction(int body_a, int body_b) {
  body_at(body_a);
  body_at(body_b);
  if (body_a == body_b) throw std::invalid_argument("broad phase: a body cannot interact with itself");
  const std::pair<int, int> key = std::minmax(body_a, body_b);
  if (std::find(interactions_.begin(), interactions_.end(), key) == interactions_.end()) interactions_.push_back(key);
  std::sort(interactions_.begin(), interactions_.end());
}

void BroadPhase::update_surface(int body, const std::array<std::vector<double>, 3>& x, double margin) {
  Body& b = body_at(body);
  if (!b.surface) throw std::invalid_argument("broad phase: body " + std::to_string(body) + " is not a surface");
  for (std::size_t p = 0; p < b.patches.size(); ++p) {
    SurfacePatch& patch = b.patches[p];
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (fe::Index n : patch.nodes)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], x[c][n]);
        hi[c] = std::max(hi[c], x[c][n]);
      }
    patch.box.lower = lo.array() - margin;
    patch.box.upper = hi.array() + margin;
    fcl_->objects[b.first_object + p]->set_box(patch.box);
  }
  if (static_cast<std::size_t>(body) < fcl_->managers.size() && fcl_->managers[body]->size() > 0)
    fcl_->managers[body]->update();
}

void BroadPhase::update_box(int body, const Aabb& box) {
  Body& b = body_at(body);
  if (b.surface) throw std::invalid_argument("broad phase: body " + std::to_string(body) + " is a surface");
  if (!box.valid()) throw std::invalid_argument("broad phase: invalid box for body " + std::to_string(body));
  b.patches[0].box = box;
  fcl_->objects[b.first_object]->set_box(box);
  fcl_->managers[body]->update();
}

const std::vector<CandidatePair>& BroadPhase::find_pairs() {
  pairs_.clear();
  CollectData data{&fcl_->owner, &pairs_};
  for (const auto& [a, b] : interactions_) fcl_->managers[a]->collide(fcl_->managers[b].get(), &data, collect);
  std::sort(pairs_.begin(), pairs_.end());
  pairs_.erase(std::unique(pairs_.begin(), pairs_.end()), pairs_.end());
  return pairs_;
}

std::vector<CandidatePair> BroadPhase::brute_force_pairs() const {
  std::vector<CandidatePair> out;
  for (const auto& [a, b] : interactions_) {
    const Body& A = bodies_[a];
    const Body& B = bodies_[b];
    for (std::size_t i = 0; i < A.patches.size(); ++i)
      for (std::size_t j = 0; j < B.patches.size(); ++j)
        if (A.patches[i].box.overlaps(B.patches[j].box))
          out.push_back({a, static_cast<std::int32_t>(i), b, static_cast<std::int32_t>(j)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace cosim::coupling
