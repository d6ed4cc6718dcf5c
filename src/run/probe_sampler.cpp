#include "src/run/probe_sampler.hpp"

#include <string>

#include "src/common/error.hpp"

namespace cosim::app {

ProbeSampler::ProbeSampler(std::size_t probe, double every_s, double end_time_s, KeepGoing keep_going)
    : SampledObserver(every_s, /*sample_final_state=*/false), probe_(probe), keep_going_(std::move(keep_going)) {
  const std::size_t expected = static_cast<std::size_t>(end_time_s / every_s) + 2;
  record_.time_s.reserve(expected);
  record_.values.reserve(expected);
}

void ProbeSampler::sample(const SceneModel& model, StopToken& stop) {
  const ProbeValues v = model.probe_values(probe_);
  if (v.size() != 3)
    throw Error({}, "probe " + model.spec().probes.at(probe_).name + " has " + std::to_string(v.size()) +
                        " columns; the sampler records three-column (point, finger_tip, body_center) probes");
  const std::array<double, 3> u{v[0], v[1], v[2]};
  record_.time_s.push_back(model.time());
  record_.values.push_back(u);
  if (keep_going_ && !keep_going_(model.time(), u)) stop.request();
}

}  // namespace cosim::app
