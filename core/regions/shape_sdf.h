// \brief Signed distance (negative inside) and bounding box of a scene Shape in D dimensions.
// Exact for spheres (with or without a shape mode), ellipsoids, boxes and half-spaces; union (min) and difference (max with the negated
// rest) give the correct sign everywhere and the exact distance away from creases.
#pragma once

#include <limits>

#include "core/grid/grid.h"
#include "core/scene/scene.h"

namespace bubblesim {

template <int D>
struct Box {
  Vec<D> lo = Vec<D>::Constant(-std::numeric_limits<double>::infinity());
  Vec<D> hi = Vec<D>::Constant(std::numeric_limits<double>::infinity());
};

template <int D>
double signedDistance(const Shape& shape, const Vec<D>& x);

// The region {signedDistance < 0} lies inside; unbounded shapes give infinite extents.
template <int D>
Box<D> boundingBox(const Shape& shape);

// "sphere", "box", ...: for messages and summaries.
const char* shapeTypeName(const Shape& shape);

}  // namespace bubblesim
