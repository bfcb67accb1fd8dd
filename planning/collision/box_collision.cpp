#include "planning/collision/box_collision.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <memory>

namespace occloop {
namespace {
fcl::CollisionObjectd toFcl(const Box3D& b) {
  auto shape = std::make_shared<fcl::Boxd>(b.size.x(), b.size.y(), b.size.z());
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = b.rotation.toRotationMatrix();
  tf.translation() = b.center;
  return fcl::CollisionObjectd(shape, tf);
}
}  // namespace

bool boxesCollide(const Box3D& a, const Box3D& b) {
  const auto oa = toFcl(a), ob = toFcl(b);
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(&oa, &ob, request, result);
  return result.isCollision();
}

double boxDistance(const Box3D& a, const Box3D& b) {
  if (boxesCollide(a, b)) return 0.0;
  const auto oa = toFcl(a), ob = toFcl(b);
  fcl::DistanceRequestd request;
  request.enable_nearest_points = false;
  fcl::DistanceResultd result;
  fcl::distance(&oa, &ob, request, result);
  return result.min_distance;
}

}  // namespace occloop
