#pragma once
// Exact collision checks between oriented 3-D boxes (FCL), for the places where boxes are
// available: the ego box against annotated obstacles.

#include "core/geometry/box.hpp"

namespace occloop {

// True when the two solid boxes intersect (touching counts).
bool boxesCollide(const Box3D& a, const Box3D& b);
// Smallest distance between the boxes' surfaces; 0 when they intersect.
double boxDistance(const Box3D& a, const Box3D& b);

}  // namespace occloop
