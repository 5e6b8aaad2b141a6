#include "pmpc_perception/planar_region.h"

namespace pmpc::perception {

Eigen::Isometry3d planeFrame(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d z = normal.normalized();
  // x axis: world x projected onto the plane (world y if the plane is nearly vertical to x).
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 1e-6) {
    x = Eigen::Vector3d::UnitY() - z.y() * z;
  }
  x.normalize();
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear().col(0) = x;
  frame.linear().col(1) = z.cross(x);
  frame.linear().col(2) = z;
  frame.translation() = point;
  return frame;
}

}  // namespace pmpc::perception
