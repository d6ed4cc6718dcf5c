#include "src/run/probe_sensor.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "src/model/placement.hpp"
#include "src/model/scene_model.hpp"

namespace cosim::app {

// ---- the signal -------------------------------------------------------------------------

SensorSignal::SensorSignal(const SensorSettings& s, double first_step_s, double end_time_s)
    : settings_(s), generator_(s.seed) {
  if (s.components == 0 || s.components > kMaxComponents)
    throw Error({}, "a sensor takes 1 to " + std::to_string(kMaxComponents) + " components, got " +
                        std::to_string(s.components));
  // tau = 1 / (2 pi f_c): the first-order low-pass with corner (-3 dB) frequency f_c.
  if (s.low_pass_hz > 0.0) filter_tau_s_ = 1.0 / (2.0 * std::numbers::pi * s.low_pass_hz);
  // The step ends within the latency, with room for the step to halve, plus the two
  // around the delayed time.
  std::size_t capacity = 4;
  if (s.latency_s > 0.0 && first_step_s > 0.0)
    capacity += static_cast<std::size_t>(std::ceil(2.0 * s.latency_s / first_step_s));
  ring_.resize(capacity);
  if (own_rate()) {
    const std::size_t rows = static_cast<std::size_t>(std::max(0.0, end_time_s) * s.rate_hz) + 2;
    record_time_.reserve(rows);
    record_values_.reserve(rows * s.components);
  }
}

const SensorSignal::Entry& SensorSignal::entry(std::size_t age) const {
  return ring_[(head_ + ring_.size() - age) % ring_.size()];
}

void SensorSignal::advance(double t, std::span<const double> x) {
  const std::size_t k = settings_.components;
  if (x.size() != k)
    throw Error({}, "a sensor of " + std::to_string(k) + " components got " + std::to_string(x.size()) + " values");
  if (!started_) {
    std::copy(x.begin(), x.end(), y_.begin());
    initial_ = y_;
    started_ = true;
    head_ = 0;
    stored_ = 1;
  } else {
    const double dt = t - entry(0).t;
    if (filter_tau_s_ > 0.0) {
      // Exact for an input held over the step: 1 - exp(-dt / tau) (-expm1 keeps its digits).
      const double gain = -std::expm1(-dt / filter_tau_s_);
      for (std::size_t c = 0; c < k; ++c) y_[c] += gain * (x[c] - y_[c]);
    } else {
      std::copy(x.begin(), x.end(), y_.begin());
    }
    head_ = (head_ + 1) % ring_.size();
    if (stored_ == ring_.size())
      initial_dropped_ = true;  // the initial entry is overwritten now
    else
      ++stored_;
  }
  Entry& e = ring_[head_];
  e.t = t;
  e.y = y_;
  if (!own_rate()) return;
  // Samples t_k = k / rate in (previous step end, t]; the slack of the sample clock
  // (src/run/sample_clock.hpp) keeps a t_k that equals t up to rounding from waiting a step.
  std::array<double, kMaxComponents> row{};
  while (true) {
    const double tk = next_sample_index_ / settings_.rate_hz;
    if (tk > t * (1.0 + 1e-12) + 1e-15) break;
    take(std::min(tk, t), std::span(row.data(), k));
    record_time_.push_back(tk);
    record_values_.insert(record_values_.end(), row.begin(), row.begin() + static_cast<std::ptrdiff_t>(k));
    next_sample_index_ += 1.0;
  }
}

void SensorSignal::delayed(double t, std::span<double> out) const {
  const std::size_t k = settings_.components;
  const double tq = settings_.latency_s > 0.0 ? t - settings_.latency_s : t;
  const std::size_t held = stored_;
  const Entry& newest = entry(0);
  if (tq >= newest.t) {
    std::copy(newest.y.begin(), newest.y.begin() + static_cast<std::ptrdiff_t>(k), out.begin());
    return;
  }
  // The newest entry at or before tq (entries are in time order, oldest at age held - 1).
  std::size_t lo = 0, hi = held;  // answer in [lo, hi): the smallest age with t <= tq
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (entry(mid).t <= tq)
      hi = mid;
    else
      lo = mid + 1;
  }
  if (lo == held) {
    if (!initial_dropped_) {  // before the first step end: the initial value
      std::copy(initial_.begin(), initial_.begin() + static_cast<std::ptrdiff_t>(k), out.begin());
      return;
    }
    throw Error({}, "sensor latency buffer too short: the step fell below half the first step (latency " +
                        std::to_string(settings_.latency_s) + " s)");
  }
  const Entry& before = entry(lo);
  if (before.t == tq) {
    std::copy(before.y.begin(), before.y.begin() + static_cast<std::ptrdiff_t>(k), out.begin());
    return;
  }
  const Entry& after = entry(lo - 1);  // lo > 0: tq < newest.t
  const double w = (tq - before.t) / (after.t - before.t);
  for (std::size_t c = 0; c < k; ++c) out[c] = before.y[c] + w * (after.y[c] - before.y[c]);
}

void SensorSignal::take(double t, std::span<double> out) {
  delayed(t, out);
  if (settings_.noise_std > 0.0)
    for (std::size_t c = 0; c < settings_.components; ++c) out[c] += settings_.noise_std * standard_normal(generator_);
}

void SensorSignal::sample(double t, std::span<double> out) { take(t, out); }

double SensorSignal::standard_normal(std::mt19937_64& g) {
  // Two uniforms on (0, 1] and [0, 1) from the top 53 bits (exact doubles).
  constexpr double kUnit = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = 1.0 - static_cast<double>(g() >> 11) * kUnit;
  const double u2 = static_cast<double>(g() >> 11) * kUnit;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void SensorSignal::visit_state(state::StateArchive& a) {
  const std::size_t k = settings_.components;
  a.doubles("filtered", std::span(y_.data(), k));
  a.doubles("initial", std::span(initial_.data(), k));
  a.value("started", started_);
  a.value("next_sample_index", next_sample_index_);
  // The ring, oldest first; a restore may hold more entries than this run's start sized.
  const std::size_t n = a.size("ring_entries", stored_);
  std::vector<double> flat(n * (k + 1));
  if (!a.reading())
    for (std::size_t i = 0; i < n; ++i) {
      const Entry& e = entry(n - 1 - i);
      flat[i * (k + 1)] = e.t;
      std::copy(e.y.begin(), e.y.begin() + static_cast<std::ptrdiff_t>(k), flat.begin() + i * (k + 1) + 1);
    }
  a.vector("ring", flat);
  a.value("initial_dropped", initial_dropped_);
  if (a.reading()) {
    if (ring_.size() < n) ring_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      Entry& e = ring_[i];
      e.t = flat[i * (k + 1)];
      std::copy(flat.begin() + i * (k + 1) + 1, flat.begin() + (i + 1) * (k + 1), e.y.begin());
    }
    head_ = n == 0 ? 0 : n - 1;
    stored_ = n;
  }
  // The generator as its standard text form (the state words in decimal, portable).
  std::string text;
  if (!a.reading()) {
    std::ostringstream os;
    os << generator_;
    text = os.str();
  }
  std::vector<unsigned char> bytes(a.size("generator_length", text.size()));
  if (!a.reading()) std::copy(text.begin(), text.end(), bytes.begin());
  a.vector("generator", bytes);
  if (a.reading()) {
    std::istringstream is(std::string(bytes.begin(), bytes.end()));
    is >> generator_;
  }
  const std::size_t rows = a.size("record_rows", record_time_.size());
  if (a.reading()) {
    record_time_.resize(rows);
    record_values_.resize(rows * k);
  }
  a.vector("record_time", record_time_);
  a.vector("record_values", record_values_);
}

// ---- the marker -----------------------------------------------------------------------------

MarkerGeometry::MarkerGeometry(const SceneModel& model, std::size_t probe) : probe_(probe) {
  const ProbeSpec& spec = model.spec().probes.at(probe);
  const ProbeDefinition& d = model.probes().at(probe);
  columns_ = d.columns;
  fe_nodes_ = d.kind == ProbeKind::Point || d.kind == ProbeKind::FingerTip;
  if (!spec.sensor) return;
  const SensorSpec& s = *spec.sensor;
  has_offset_ = fe_nodes_ && s.stand_off_m != Vec3d{0.0, 0.0, 0.0};
  has_frame_ = s.frame.has_value();
  if (has_frame_) {
    frame_rotation_ = rotation_of(s.frame->transform);
    frame_translation_ = to_vector(s.frame->transform.translation_m);
    columns_ = {{"x", "m"}, {"y", "m"}, {"z", "m"}};
  }
  if (!fe_nodes_) return;
  fe_body_ = d.fe_body;
  const fe::Model& m = model.fe_model(fe_body_);
  const fe::Mesh& mesh = m.mesh();
  for (const fe::Index i : d.nodes) reference_probe_ += Eigen::Vector3d(mesh.x[i], mesh.y[i], mesh.z[i]);
  reference_probe_ /= static_cast<double>(d.nodes.size());
  if (!has_offset_) return;
  offset_ =
      rotation_of(model.spec().fe_bodies.at(static_cast<std::size_t>(fe_body_)).placement) * to_vector(s.stand_off_m);
  const std::set<fe::Index> probe_nodes(d.nodes.begin(), d.nodes.end());
  std::set<fe::Index> around;
  for (const fe::ElementBlock& block : mesh.blocks) {
    const int per = fe::nodes_per_element(block.type);
    for (fe::Index e = 0; e < block.num_elements(); ++e) {
      const fe::Index* nodes = block.element_nodes(e);
      if (std::any_of(nodes, nodes + per, [&](fe::Index n) { return probe_nodes.count(n) > 0; }))
        around.insert(nodes, nodes + per);
    }
  }
  neighbours_.assign(around.begin(), around.end());
  for (const fe::Index j : neighbours_) reference_centroid_ += Eigen::Vector3d(mesh.x[j], mesh.y[j], mesh.z[j]);
  reference_centroid_ /= static_cast<double>(neighbours_.size());
}

void MarkerGeometry::measure(const SceneModel& model, std::span<double> out) const {
  const ProbeValues v = model.probe_values(probe_);
  std::copy(v.values.begin(), v.values.begin() + static_cast<std::ptrdiff_t>(v.count), out.begin());
  if (!has_offset_ && !has_frame_) return;  // the probe's value as it is, bit for bit
  Eigen::Vector3d p(v[0], v[1], v[2]);      // a displacement (point) or a position (body_center)
  if (has_offset_) {
    // Kabsch: H = sum_j (x_j - x_c)(X_j - X_c)^T = U S V^T, R = U diag(1, 1, det(U V^T)) V^T.
    const fe::Model& m = model.fe_model(fe_body_);
    const fe::Mesh& mesh = m.mesh();
    const auto& x = m.positions();
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const fe::Index j : neighbours_) centroid += Eigen::Vector3d(x[0][j], x[1][j], x[2][j]);
    centroid /= static_cast<double>(neighbours_.size());
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (const fe::Index j : neighbours_)
      H += (Eigen::Vector3d(x[0][j], x[1][j], x[2][j]) - centroid) *
           (Eigen::Vector3d(mesh.x[j], mesh.y[j], mesh.z[j]) - reference_centroid_).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
    p += R * offset_ - offset_;  // the marker's displacement
  }
  if (has_frame_) {
    // A point probe's displacement becomes the marker's position first.
    if (fe_nodes_) p += reference_probe_ + offset_;
    p = frame_rotation_ * p + frame_translation_;
  }
  out[0] = p.x(), out[1] = p.y(), out[2] = p.z();
}

// ---- settings ------------------------------------------------------------------------------

std::uint64_t name_seed(const std::string& name) {
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a 64
  for (const unsigned char c : name) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

SensorSettings sensor_settings(const ProbeSpec& probe, std::size_t components) {
  SensorSettings s;
  s.components = components;
  if (!probe.sensor) return s;
  const SensorSpec& spec = *probe.sensor;
  s.rate_hz = spec.rate_hz;
  s.latency_s = spec.latency_s;
  s.low_pass_hz = spec.low_pass_hz;
  s.noise_std = spec.noise_m;
  s.seed = spec.seed ? static_cast<std::uint64_t>(*spec.seed) : name_seed(probe.name);
  return s;
}

}  // namespace cosim::app
