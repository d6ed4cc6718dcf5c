#include "src/io/field_snapshots.hpp"

#include <cstdio>
#include <map>
#include <system_error>

#include "fe/mesh_io.hpp"

namespace cosim::app {

namespace fs = std::filesystem;

std::vector<int> field_output_bodies(const SceneModel& model) {
  const FieldOutputSpec& fields = model.spec().output.fields;
  std::vector<int> bodies;
  if (fields.bodies.empty()) {
    for (int b = 0; b < model.num_fe_bodies(); ++b) bodies.push_back(b);
    return bodies;
  }
  for (std::size_t k = 0; k < fields.bodies.size(); ++k) {
    const int found = model.fe_index(fields.bodies[k]);
    if (found < 0)
      throw SceneRuntimeError("output.fields.bodies." + std::to_string(k), "no FE body \"" + fields.bodies[k] + "\"");
    bodies.push_back(found);
  }
  return bodies;
}

bool remove_old_vtu_series(const SceneModel& model, const std::vector<int>& bodies, const fs::path& dir,
                           const std::string& stem) {
  std::error_code ec;
  const fs::path series = dir / (stem + "_fields");
  if (!fs::is_directory(series, ec)) return false;
  bool has_pvd = false;
  for (int b : bodies) {
    const fs::path pvd = dir / (stem + "_" + model.fe_name(b) + ".pvd");
    if (fs::exists(pvd, ec)) has_pvd = true;
    fs::remove(pvd, ec);
  }
  fs::remove_all(series, ec);
  if (ec) throw OutputError(series.string() + ": cannot remove the old field snapshots: " + ec.message());
  return !has_pvd;
}

// VTU + PVD snapshots of the selected FE bodies (output.fields.format: vtu).
class FieldSnapshots::VtuSeries {
 public:
  VtuSeries(fs::path dir, std::string stem) : dir_(std::move(dir)), stem_(std::move(stem)) {}
  ~VtuSeries() {
    if (done_) return;
    std::error_code ignored;
    fs::remove_all(dir_ / (stem_ + "_fields"), ignored);
  }
  void write(const SceneModel& model, const std::vector<int>& bodies) {
    const fs::path sub = dir_ / (stem_ + "_fields");
    fs::create_directories(sub);
    for (int b : bodies) {
      const fe::Model& body = model.fe_model(b);
      const fe::Mesh& m = body.mesh();
      std::vector<double> u(static_cast<std::size_t>(m.num_nodes()) * 3), v(u.size());
      for (fe::Index i = 0; i < m.num_nodes(); ++i) {
        const fe::Vec3 d = body.displacement(i), w = body.velocity(i);
        for (int c = 0; c < 3; ++c) {
          u[3 * static_cast<std::size_t>(i) + c] = d[c];
          v[3 * static_cast<std::size_t>(i) + c] = w[c];
        }
      }
      char name[256];
      std::snprintf(name, sizeof name, "%s_%05zu.vtu", model.fe_name(b).c_str(), count_);
      const auto& x = body.positions();
      fe::write_vtu((sub / name).string(), m, x[0], x[1], x[2], {{"displacement", u}, {"velocity", v}},
                    {{"von_mises", body.element_von_mises()}});
      series_[b].emplace_back(model.time(), stem_ + "_fields/" + name);
    }
    ++count_;
  }
  // A restart: snapshots 0..times.size()-1 are the first run's; those present in
  // `source` (its directory) are copied here when it is another one, and listed.
  std::size_t resume(const SceneModel& model, const std::vector<int>& bodies, const fs::path& source,
                     const std::vector<double>& times) {
    const fs::path sub = dir_ / (stem_ + "_fields");
    fs::create_directories(sub);
    std::size_t present = 0;
    for (std::size_t k = 0; k < times.size(); ++k) {
      bool all = true;
      for (int b : bodies) {
        char name[256];
        std::snprintf(name, sizeof name, "%s_%05zu.vtu", model.fe_name(b).c_str(), k);
        std::error_code ec;
        if (!fs::exists(source / name, ec)) {
          all = false;
          continue;
        }
        if (!fs::equivalent(source / name, sub / name, ec))
          fs::copy_file(source / name, sub / name, fs::copy_options::overwrite_existing);
        series_[b].emplace_back(times[k], stem_ + "_fields/" + name);
      }
      present += all;
    }
    count_ = times.size();
    return present;
  }
  void close(const SceneModel& model) {
    for (auto& [b, s] : series_) fe::write_pvd((dir_ / (stem_ + "_" + model.fe_name(b) + ".pvd")).string(), s);
    done_ = true;
  }

 private:
  fs::path dir_;
  std::string stem_;
  std::size_t count_ = 0;
  std::map<int, std::vector<std::pair<double, std::string>>> series_;
  bool done_ = false;
};

FieldSnapshots::FieldSnapshots(const SceneModel& model, std::vector<int> bodies, const fs::path& dir,
                               const std::string& stem, const Attributes& attributes)
    : SampledObserver(model.spec().output.fields.every_s), bodies_(std::move(bodies)), dir_(dir), stem_(stem) {
  const OutputSpec& output = model.spec().output;
  if (output.fields.format == FieldFormat::Xdmf) {
    FieldWriterOptions options;
    options.keep_partial = output.keep_partial;
    xdmf_ = std::make_unique<FieldWriter>(dir, stem, attributes, options);
    for (int b : bodies_) xdmf_ids_.push_back(xdmf_->add_body(model.fe_name(b), model.fe_model(b).mesh()));
  } else {
    vtu_ = std::make_unique<VtuSeries>(dir, stem);
  }
}

FieldSnapshots::~FieldSnapshots() = default;

void FieldSnapshots::visit_state(state::StateArchive& archive) {
  SampledObserver::visit_state(archive);
  times_.resize(archive.size("times", times_.size()));
  archive.vector("times", times_);
}

fs::path FieldSnapshots::source_path() const { return xdmf_ ? xdmf_->hdf5_path() : dir_ / (stem_ + "_fields"); }

std::string FieldSnapshots::resume_from(const SceneModel& model, const fs::path& source) {
  const std::size_t present =
      xdmf_ ? xdmf_->copy_snapshots(source, times_) : vtu_->resume(model, bodies_, source, times_);
  if (present >= times_.size()) return "";
  return std::to_string(times_.size() - present) + " of the " + std::to_string(times_.size()) +
         " field snapshots before the restart are not in " + source.string() +
         " (missing, or of another run): the fields output lacks them";
}

void FieldSnapshots::sample(const SceneModel& model, StopToken& /*stop*/) {
  times_.push_back(model.time());
  if (xdmf_) {
    xdmf_->begin_snapshot(model.time());
    for (std::size_t k = 0; k < bodies_.size(); ++k) xdmf_->write_model(xdmf_ids_[k], model.fe_model(bodies_[k]));
    xdmf_->end_snapshot();
  } else {
    vtu_->write(model, bodies_);
  }
}

void FieldSnapshots::finish(const SceneModel& model, const Attributes& final_attributes) {
  if (xdmf_) xdmf_->close(final_attributes);
  if (vtu_) vtu_->close(model);
}

}  // namespace cosim::app
