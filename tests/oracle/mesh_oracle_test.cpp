// The exact mesh oracle (oracle/mesh_oracle.hpp) on hand-made meshes: a ray through the inside
// of an edge two triangles share, crossing both planes from the same side, is an edge crossing
// (edge_partner names the other triangle, and the event beyond is found); a ray through a
// fold's edge (the planes crossed from opposite sides: a silhouette), a vertex, or an edge of
// one triangle only is a boundary without a partner.
#include "oracle/mesh_oracle.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

namespace ro = rayrobust::oracle;
namespace rg = rayrobust::geom;
using V = rg::Vec3<double>;

// Two triangles over the square [0,1]^2 at z = 0 (shared edge (1,0,0)-(0,1,0)), both with
// normal +z, and a far one at z = -4 below them.
std::vector<rg::Triangle<double>> flat_pair() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
          {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
          {{-8, -8, -4}, {8, -8, -4}, {0, 8, -4}}};
}

TEST(ExactMesh, ARayThroughASharedEdgeFromOneSideIsAnEdgeCrossing) {
  const ro::ExactMesh mesh(flat_pair());
  const auto v = mesh.nearest({{0.5, 0.5, 1}, {0, 0, -1}});  // (0.5, 0.5) is on the edge
  EXPECT_EQ(v.decision, ro::Decision::boundary);
  EXPECT_EQ(v.triangle, 0);
  EXPECT_EQ(v.edge_partner, 1);
  EXPECT_EQ(v.t_double, 1.0);
  EXPECT_EQ(v.beyond_triangle, 2);
  EXPECT_EQ(v.t_beyond, 5.0);
  // The same from below: the planes crossed from the other side, alike for both.
  const auto w = mesh.nearest({{0.25, 0.75, -1}, {0, 0, 1}});
  EXPECT_EQ(w.decision, ro::Decision::boundary);
  EXPECT_EQ(w.edge_partner, 1);
  EXPECT_EQ(w.beyond_triangle, -1);
}

TEST(ExactMesh, AFoldAVertexOrALoneEdgeHasNoPartner) {
  // A fold: the second triangle turned down about the shared edge (normal (-1, -1, -1)), so
  // that a steep ray down through the edge's point (0.5, 0.5, 0) crosses the first plane from
  // above (u . n = -4) and the second from below (u . n = 2): it touches the fold's edge.
  const std::vector<rg::Triangle<double>> fold{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                                               {{1, 0, 0}, {0, 1, 0}, {1, 1, -1}}};
  const ro::ExactMesh folded(fold);
  const auto f = folded.nearest({{0.25, 0.25, 1}, {1, 1, -4}});
  EXPECT_EQ(f.decision, ro::Decision::boundary);
  EXPECT_EQ(f.t_double, 0.25);
  EXPECT_EQ(f.t_next, 0.25);  // both triangles met there
  EXPECT_EQ(f.edge_partner, -1);
  // Less steep, (1, 1, -1): u . n = -1 and 1 - 1 + 1 = -1, one side: an edge crossing.
  const auto g = folded.nearest({{-0.5, -0.5, 1}, {1, 1, -1}});
  EXPECT_EQ(g.decision, ro::Decision::boundary);
  EXPECT_EQ(g.edge_partner, 1);
  const ro::ExactMesh mesh(flat_pair());
  const auto vertex = mesh.nearest({{1, 0, 1}, {0, 0, -1}});  // the shared vertex (1, 0, 0)
  EXPECT_EQ(vertex.decision, ro::Decision::boundary);
  EXPECT_EQ(vertex.edge_partner, -1);
  const auto lone = mesh.nearest({{0.5, 0, 1}, {0, 0, -1}});  // an edge of triangle 0 only
  EXPECT_EQ(lone.decision, ro::Decision::boundary);
  EXPECT_EQ(lone.triangle, 0);
  EXPECT_EQ(lone.edge_partner, -1);
  const auto inside = mesh.nearest({{0.25, 0.25, 1}, {0, 0, -1}});
  EXPECT_EQ(inside.decision, ro::Decision::hit);
  EXPECT_EQ(inside.edge_partner, -1);
}

}  // namespace
