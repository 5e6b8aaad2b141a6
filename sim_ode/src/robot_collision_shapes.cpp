#include "robot_collision_shapes.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <stdexcept>

namespace pmpc::sim::detail {

std::vector<CollisionShape> loadCollisionShapes(const model::Model& model,
                                                const std::string& urdfPath,
                                                const std::vector<std::string>& footFrames) {
  if (footFrames.size() != 4) {
    throw std::runtime_error("simulation: expected 4 foot frames, got " +
                             std::to_string(footFrames.size()));
  }
  const urdf::ModelInterfaceSharedPtr urdfModel = urdf::parseURDFFile(urdfPath);
  if (!urdfModel) {
    throw std::runtime_error("simulation: cannot parse URDF '" + urdfPath + "'");
  }
  std::vector<CollisionShape> shapes;
  std::vector<int> footSpheres(4, 0);
  std::vector<urdf::LinkSharedPtr> links;
  urdfModel->getLinks(links);
  for (const auto& link : links) {
    if (link->collision_array.empty()) {
      continue;
    }
    if (!model.hasFrame(link->name)) {
      throw std::runtime_error("simulation: URDF link '" + link->name + "' of '" + urdfPath +
                               "' has no frame in the model");
    }
    const model::Frame& frame =
        model.frames[static_cast<std::size_t>(model.frameIndex(link->name))];
    int foot = -1;
    for (int i = 0; i < 4; ++i) {
      foot = footFrames[static_cast<std::size_t>(i)] == link->name ? i : foot;
    }
    for (const auto& collision : link->collision_array) {
      if (!collision->geometry) {
        continue;
      }
      CollisionShape shape;
      shape.link = link->name;
      shape.body = frame.body;
      const urdf::Pose& origin = collision->origin;
      const Eigen::Quaterniond rotation(origin.rotation.w, origin.rotation.x, origin.rotation.y,
                                        origin.rotation.z);
      const Eigen::Vector3d position(origin.position.x, origin.position.y, origin.position.z);
      // body <- frame <- collision origin
      shape.rotationInBody = frame.placement.rotation * rotation.normalized().toRotationMatrix();
      shape.translationInBody = frame.placement.act(position);
      const urdf::Geometry& geometry = *collision->geometry;
      if (geometry.type == urdf::Geometry::BOX) {
        const auto& box = static_cast<const urdf::Box&>(geometry);
        shape.type = CollisionShape::Type::Box;
        shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      } else if (geometry.type == urdf::Geometry::CYLINDER) {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
        shape.type = CollisionShape::Type::Cylinder;
        shape.radius = cylinder.radius;
        shape.length = cylinder.length;
      } else if (geometry.type == urdf::Geometry::SPHERE) {
        shape.type = CollisionShape::Type::Sphere;
        shape.radius = static_cast<const urdf::Sphere&>(geometry).radius;
        if (foot >= 0) {
          shape.foot = foot;
          ++footSpheres[static_cast<std::size_t>(foot)];
        }
      } else {
        continue;  // meshes: not used for collision here
      }
      shapes.push_back(shape);
    }
  }
  for (int i = 0; i < 4; ++i) {
    if (footSpheres[static_cast<std::size_t>(i)] != 1) {
      throw std::runtime_error("simulation: foot frame '" +
                               footFrames[static_cast<std::size_t>(i)] + "' of '" + urdfPath +
                               "' must have exactly one collision sphere, has " +
                               std::to_string(footSpheres[static_cast<std::size_t>(i)]));
    }
  }
  return shapes;
}

}  // namespace pmpc::sim::detail
