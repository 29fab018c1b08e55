#include "model/shape.h"

namespace ccert::model {

const char* ShapeKindName(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kBox:
      return "box";
    case ShapeKind::kSphere:
      return "sphere";
    case ShapeKind::kCylinder:
      return "cylinder";
    case ShapeKind::kCapsule:
      return "capsule";
    case ShapeKind::kHalfSpace:
      return "half_space";
    case ShapeKind::kMesh:
      return "mesh";
  }
  return "unknown";
}

}  // namespace ccert::model
