#include "perceptive_mpc/model/urdf_model_builder.h"

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Geometry>

#include "perceptive_mpc/model/model_error.h"

namespace pmpc::model {
namespace {

Pose toPose(const urdf::Pose& pose) {
  Pose out;
  const Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                    pose.rotation.z);
  out.rotation = rotation.normalized().toRotationMatrix();
  out.translation = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return out;
}

/// Link inertia in the link frame (URDF gives it about the centre of mass in the inertial frame).
RigidInertia linkInertia(const urdf::Inertial& inertial) {
  const Pose comFrame = toPose(inertial.origin);
  Eigen::Matrix3d inertiaInComFrame;
  inertiaInComFrame << inertial.ixx, inertial.ixy, inertial.ixz, inertial.ixy, inertial.iyy,
      inertial.iyz, inertial.ixz, inertial.iyz, inertial.izz;
  const Eigen::Matrix3d inertiaAboutCom =
      comFrame.rotation * inertiaInComFrame * comFrame.rotation.transpose();
  return RigidInertia::fromCentreOfMass(inertial.mass, comFrame.translation, inertiaAboutCom);
}

const char* jointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

class TreeBuilder {
 public:
  TreeBuilder(const std::vector<std::string>& jointOrder, const std::string& source)
      : jointOrder_(jointOrder), source_(source) {
    if (jointOrder.empty()) {
      fail("empty joint order: the canonical joint order must be given explicitly");
    }
    for (std::size_t j = 0; j < jointOrder.size(); ++j) {
      if (!jointIndex_.emplace(jointOrder[j], static_cast<int>(j)).second) {
        fail("joint '" + jointOrder[j] + "' appears twice in the joint order");
      }
    }
    model_.sourceFile = source;
    model_.jointNames = jointOrder;
    model_.bodies.resize(jointOrder.size() + 1);
    model_.jointLimits.resize(jointOrder.size());
  }

  Model build(const urdf::ModelInterface& urdfModel) {
    const urdf::LinkConstSharedPtr base = floatingBaseLink(urdfModel);
    model_.bodies[0].name = base->name;
    addLink(*base, 0, Pose{});
    checkAllJointsFound(urdfModel);
    for (std::size_t k = 1; k < model_.bodies.size(); ++k) {
      if (model_.bodies[k].parent >= static_cast<int>(k)) {
        fail("joint order must list parents before children: '" + jointOrder_[k - 1] +
             "' comes before its parent joint '" +
             jointOrder_[static_cast<std::size_t>(model_.bodies[k].parent - 1)] + "'");
      }
    }
    if (!(model_.bodies[0].inertia.mass > 0.0)) {
      fail("the floating base '" + base->name + "' (with its fixed links) has no mass");
    }
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ModelError("URDF " + source_ + ": " + what);
  }

  urdf::LinkConstSharedPtr floatingBaseLink(const urdf::ModelInterface& urdfModel) const {
    const urdf::LinkConstSharedPtr root = urdfModel.getRoot();
    if (!root) {
      fail("no root link");
    }
    if (root->name != "world") {
      return root;
    }
    if (root->child_joints.size() == 1 && root->child_joints[0]->type == urdf::Joint::FLOATING) {
      return root->child_links[0];
    }
    std::string attached;
    for (const auto& joint : root->child_joints) {
      attached += (attached.empty() ? "" : ", ") + std::string("'") + joint->child_link_name +
                  "' by " + jointTypeName(joint->type) + " joint '" + joint->name + "'";
    }
    fail("no floating base: the root link is 'world' (attached: " + attached +
         "), i.e. the robot is fixed to the world; pmpc_model needs a free-floating root link");
  }

  void addLink(const urdf::Link& link, int body, const Pose& placementInBody) {
    model_.frames.push_back(Frame{link.name, body, placementInBody});
    if (link.inertial) {
      model_.bodies[static_cast<std::size_t>(body)].inertia +=
          linkInertia(*link.inertial).expressedIn(placementInBody);
    }
    for (std::size_t c = 0; c < link.child_joints.size(); ++c) {
      const urdf::Joint& joint = *link.child_joints[c];
      const urdf::Link& child = *link.child_links[c];
      const Pose jointFrame = placementInBody * toPose(joint.parent_to_joint_origin_transform);
      if (joint.type == urdf::Joint::FIXED) {
        addLink(child, body, jointFrame);
        continue;
      }
      if (joint.type != urdf::Joint::REVOLUTE && joint.type != urdf::Joint::CONTINUOUS) {
        fail("joint '" + joint.name + "' has unsupported type " + jointTypeName(joint.type) +
             " (only revolute, continuous and fixed joints)");
      }
      const auto found = jointIndex_.find(joint.name);
      if (found == jointIndex_.end()) {
        fail("movable joint '" + joint.name + "' is missing from the joint order");
      }
      const int index = found->second;
      Body& movedBody = model_.bodies[static_cast<std::size_t>(index + 1)];
      movedBody.name = child.name;
      movedBody.parent = body;
      movedBody.jointPlacement = jointFrame;
      const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
      if (!(axis.norm() > 0.0)) {
        fail("joint '" + joint.name + "' has a zero axis");
      }
      movedBody.axis = axis.normalized();
      JointLimits& limits = model_.jointLimits[static_cast<std::size_t>(index)];
      if (joint.limits) {
        limits = JointLimits{joint.limits->lower, joint.limits->upper, joint.limits->velocity,
                             joint.limits->effort};
      }
      found_.insert(joint.name);
      addLink(child, index + 1, Pose{});
    }
  }

  void checkAllJointsFound(const urdf::ModelInterface& urdfModel) const {
    for (const auto& name : jointOrder_) {
      if (found_.count(name) == 0) {
        std::string movable;
        for (const auto& [jointName, joint] : urdfModel.joints_) {
          if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS) {
            movable += (movable.empty() ? "" : ", ") + jointName;
          }
        }
        fail("unknown joint '" + name + "' in the joint order (movable joints: " + movable + ")");
      }
    }
  }

  const std::vector<std::string>& jointOrder_;
  std::string source_;
  std::map<std::string, int> jointIndex_;
  std::set<std::string> found_;
  Model model_;
};

}  // namespace

Model buildModelFromUrdfString(const std::string& urdfText,
                               const std::vector<std::string>& jointOrder,
                               const std::string& sourceName) {
  const urdf::ModelInterfaceSharedPtr urdfModel = urdf::parseURDF(urdfText);
  if (!urdfModel) {
    throw ModelError("URDF " + sourceName +
                     ": malformed URDF (urdfdom could not parse the XML or its robot element)");
  }
  return TreeBuilder(jointOrder, sourceName).build(*urdfModel);
}

Model buildModelFromUrdfFile(const std::string& urdfPath,
                             const std::vector<std::string>& jointOrder) {
  std::ifstream file(urdfPath);
  if (!file) {
    throw ModelError("cannot open URDF file '" + urdfPath + "'");
  }
  std::stringstream text;
  text << file.rdbuf();
  return buildModelFromUrdfString(text.str(), jointOrder, "'" + urdfPath + "'");
}

}  // namespace pmpc::model
