#include "src/model/placement.hpp"

#include <Eigen/Geometry>
#include <numbers>

namespace cosim::app {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// R of x_world = R x_local + t (SceneSpec: R = Rz Ry Rx for Euler angles).
Matrix3d rotation_of(const PlacementSpec& p) {
  constexpr double deg = std::numbers::pi / 180.0;
  switch (p.rotation) {
    case PlacementSpec::Rotation::None: return Matrix3d::Identity();
    case PlacementSpec::Rotation::AxisAngle:
      return Eigen::AngleAxisd(p.angle_deg * deg, Vector3d(p.axis[0], p.axis[1], p.axis[2]).normalized())
          .toRotationMatrix();
    case PlacementSpec::Rotation::Euler:
      return (Eigen::AngleAxisd(p.euler_deg[2] * deg, Vector3d::UnitZ()) *
              Eigen::AngleAxisd(p.euler_deg[1] * deg, Vector3d::UnitY()) *
              Eigen::AngleAxisd(p.euler_deg[0] * deg, Vector3d::UnitX()))
          .toRotationMatrix();
    case PlacementSpec::Rotation::Sequence: {
      Matrix3d R = Matrix3d::Identity();
      for (const auto& step : p.sequence)
        R = Eigen::AngleAxisd(step.angle_deg * deg, Vector3d(step.axis[0], step.axis[1], step.axis[2]).normalized())
                .toRotationMatrix() *
            R;
      return R;
    }
  }
  return Matrix3d::Identity();
}

}  // namespace cosim::app
