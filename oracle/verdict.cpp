#include "oracle/verdict.hpp"

namespace rayrobust::oracle {

const char* to_string(Decision d) {
  switch (d) {
    case Decision::miss: return "miss";
    case Decision::hit: return "hit";
    case Decision::boundary: return "boundary";
  }
  return "?";
}

const char* to_string(BoundaryKind k) {
  switch (k) {
    case BoundaryKind::none: return "none";
    case BoundaryKind::edge: return "edge";
    case BoundaryKind::vertex: return "vertex";
    case BoundaryKind::coplanar: return "coplanar";
    case BoundaryKind::origin: return "origin";
    case BoundaryKind::degenerate: return "degenerate";
    case BoundaryKind::tangent: return "tangent";
  }
  return "?";
}

const char* to_string(Stage s) {
  switch (s) {
    case Stage::interval: return "interval";
    case Stage::ring: return "ring";
    case Stage::rational: return "rational";
  }
  return "?";
}

}  // namespace rayrobust::oracle
