// SPDX-License-Identifier: GPL-3.0-or-later
// 3MF through lib3mf: new models, copies, refusals.
#include "formats/mesh_readers.h"
#include "formats/threemf.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace meshmark;

namespace
{
PolygonMesh Tetrahedron()
{
  PolygonMesh m;
  m.xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  m.conn = { 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3 };
  m.offsets = { 0, 3, 6, 9, 12 };
  return m;
}
} // namespace

TEST(ThreeMf, NewModelsReadBackAndAreTheSameBytesEachTime)
{
  const std::string a = FormatThreeMf(Tetrahedron()), b = FormatThreeMf(Tetrahedron());
  EXPECT_EQ(a, b);
  const MeshData m = ParseThreeMf(a, "t.3mf", {});
  EXPECT_EQ(m.xyz, Tetrahedron().xyz);
  EXPECT_EQ(m.polys.conn, Tetrahedron().conn);
}

TEST(ThreeMf, PatchMovesTheVerticesOnly)
{
  const std::string a = FormatThreeMf(Tetrahedron());
  std::vector<double> xyz = Tetrahedron().xyz;
  xyz[11] = 1.5;
  const std::string c = PatchThreeMf(a, "t.3mf", xyz);
  EXPECT_EQ(PatchThreeMf(a, "t.3mf", xyz), c);
  const MeshData m = ParseThreeMf(c, "c.3mf", {});
  EXPECT_EQ(m.xyz, xyz);
  EXPECT_EQ(m.polys.conn, Tetrahedron().conn);
  EXPECT_THROW(PatchThreeMf(a, "t.3mf", { 1, 2, 3 }), std::invalid_argument);
}

TEST(ThreeMf, GarbageIsAnInputError)
{
  EXPECT_THROW(ParseThreeMf("PK\x03\x04 not really a zip", "g.3mf", {}), InputError);
  EXPECT_THROW(ParseThreeMf("", "e.3mf", {}), InputError);
  const std::string a = FormatThreeMf(Tetrahedron());
  EXPECT_THROW(ParseThreeMf(a.substr(0, a.size() / 2), "h.3mf", {}), InputError);
  ReadLimits three;
  three.max_vertices = 3;
  EXPECT_THROW(ParseThreeMf(a, "t.3mf", three), InputError);
}
