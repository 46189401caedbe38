#include "core/regions/shape_sdf.h"

#include <algorithm>
#include <cmath>

#include "core/regions/ellipsoid_distance.h"
#include "core/regions/mode_shape_distance.h"

namespace bubblesim {
namespace {

template <int D>
Vec<D> toVec(const Point& p) {
  Vec<D> v;
  for (int a = 0; a < D; ++a) v[a] = p[a];
  return v;
}

// x relative to the ellipsoid's centre, in its own frame.
template <int D>
Vec<D> inEllipsoidFrame(const Shape& shape, const Vec<D>& x) {
  const Vec<D> r = x - toVec<D>(shape.center);
  Vec<D> y;
  for (int k = 0; k < D; ++k) y[k] = r.dot(toVec<D>(shape.axes[static_cast<std::size_t>(k)]));
  return y;
}

template <int D>
double sphereSignedDistance(const Shape& shape, const Vec<D>& x) {
  const Vec<D> r = x - toVec<D>(shape.center);
  if (shape.mode_n == 0) return r.norm() - shape.radius;
  const ShapeMode mode{shape.radius, shape.mode_n, shape.mode_amplitude};
  return modeShapeSignedDistance<D>(mode, toVec<D>(shape.mode_axis), r);
}

}  // namespace

template <int D>
double signedDistance(const Shape& shape, const Vec<D>& x) {
  switch (shape.kind) {
    case Shape::Kind::kSphere:
      return sphereSignedDistance<D>(shape, x);
    case Shape::Kind::kEllipsoid:
      return ellipsoidSignedDistance<D>(toVec<D>(shape.semi_axes), inEllipsoidFrame<D>(shape, x));
    case Shape::Kind::kBox: {
      const Vec<D> lo = toVec<D>(shape.min), hi = toVec<D>(shape.max);
      const Vec<D> c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
      const Vec<D> q = (x - c).cwiseAbs() - h;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case Shape::Kind::kHalfSpace:
      return (x - toVec<D>(shape.point)).dot(toVec<D>(shape.normal));
    case Shape::Kind::kUnion: {
      double d = std::numeric_limits<double>::infinity();
      for (const Shape& c : shape.children) d = std::min(d, signedDistance<D>(c, x));
      return d;
    }
    case Shape::Kind::kDifference: {
      double d = signedDistance<D>(shape.children.front(), x);
      for (std::size_t i = 1; i < shape.children.size(); ++i)
        d = std::max(d, -signedDistance<D>(shape.children[i], x));
      return d;
    }
    case Shape::Kind::kIntersection: {
      double d = -std::numeric_limits<double>::infinity();
      for (const Shape& c : shape.children) d = std::max(d, signedDistance<D>(c, x));
      return d;
    }
  }
  return std::numeric_limits<double>::infinity();
}

template <int D>
Box<D> boundingBox(const Shape& shape) {
  Box<D> b;
  switch (shape.kind) {
    case Shape::Kind::kSphere: {
      const double reach = shape.radius * (1.0 + std::abs(shape.mode_amplitude));  // |P_n| ≤ 1
      b.lo = toVec<D>(shape.center).array() - reach;
      b.hi = toVec<D>(shape.center).array() + reach;
      break;
    }
    case Shape::Kind::kEllipsoid: {
      // Along scene axis k the ellipsoid reaches sqrt(Σ_i (e_i · axes[i]_k)²) from its centre.
      Vec<D> reach = Vec<D>::Zero();
      for (int i = 0; i < D; ++i)
        for (int k = 0; k < D; ++k) {
          const double c = shape.semi_axes[static_cast<std::size_t>(i)] *
                           shape.axes[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
          reach[k] += c * c;
        }
      reach = reach.cwiseSqrt();
      b.lo = toVec<D>(shape.center) - reach;
      b.hi = toVec<D>(shape.center) + reach;
      break;
    }
    case Shape::Kind::kBox:
      b.lo = toVec<D>(shape.min);
      b.hi = toVec<D>(shape.max);
      break;
    case Shape::Kind::kHalfSpace: {
      // Bounded on one side only when the normal is axis-aligned.
      const Vec<D> n = toVec<D>(shape.normal), p = toVec<D>(shape.point);
      for (int a = 0; a < D; ++a) {
        if (std::abs(std::abs(n[a]) - 1.0) > 1e-12) continue;
        if (n[a] > 0)
          b.hi[a] = p[a];
        else
          b.lo[a] = p[a];
      }
      break;
    }
    case Shape::Kind::kUnion:
      b.lo.setConstant(std::numeric_limits<double>::infinity());
      b.hi.setConstant(-std::numeric_limits<double>::infinity());
      for (const Shape& c : shape.children) {
        const Box<D> cb = boundingBox<D>(c);
        b.lo = b.lo.cwiseMin(cb.lo);
        b.hi = b.hi.cwiseMax(cb.hi);
      }
      break;
    case Shape::Kind::kDifference:
      b = boundingBox<D>(shape.children.front());
      break;
    case Shape::Kind::kIntersection:  // inside every child's box (a half-space's is unbounded)
      for (const Shape& c : shape.children) {
        const Box<D> cb = boundingBox<D>(c);
        b.lo = b.lo.cwiseMax(cb.lo);
        b.hi = b.hi.cwiseMin(cb.hi);
      }
      break;
  }
  return b;
}

const char* shapeTypeName(const Shape& shape) {
  switch (shape.kind) {
    case Shape::Kind::kSphere:
      return "sphere";
    case Shape::Kind::kBox:
      return "box";
    case Shape::Kind::kHalfSpace:
      return "halfspace";
    case Shape::Kind::kEllipsoid:
      return "ellipsoid";
    case Shape::Kind::kUnion:
      return "union";
    case Shape::Kind::kDifference:
      return "difference";
    case Shape::Kind::kIntersection:
      return "intersection";
  }
  return "?";
}

template double signedDistance<2>(const Shape&, const Vec<2>&);
template double signedDistance<3>(const Shape&, const Vec<3>&);
template Box<2> boundingBox<2>(const Shape&);
template Box<3> boundingBox<3>(const Shape&);

}  // namespace bubblesim
