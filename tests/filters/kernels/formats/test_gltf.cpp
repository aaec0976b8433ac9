// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 2.0: the flattened scene, the faithful copy, hostile files.
#include "formats/gltf.h"
#include "formats/mesh_formats.h"
#include "formats/mesh_readers.h"
#include "formats/text.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

using namespace meshmark;
using ojson = nlohmann::ordered_json;

namespace
{
// A square pyramid: 5 points, 6 triangles.
PolygonMesh Pyramid()
{
  PolygonMesh m;
  m.xyz = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1 };
  m.conn = { 0, 2, 1, 0, 3, 2, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4 };
  m.offsets = { 0, 3, 6, 9, 12, 15, 18 };
  return m;
}

// The JSON of a .gltf (text) edited by fn.
template<class Fn>
std::string Edited(const std::string& gltf, Fn&& fn)
{
  ojson j = ojson::parse(gltf);
  fn(j);
  return j.dump();
}
} // namespace

TEST(Gltf, NewAssetsReadBack)
{
  const PolygonMesh p = Pyramid();
  for (const std::string& bytes : { FormatGlb(p), FormatGltf(p) })
  {
    const MeshData m = ParseGltf(bytes, "p.glb", {});
    EXPECT_EQ(m.xyz, p.xyz);
    EXPECT_EQ(m.polys.conn, p.conn);
  }
}

TEST(Gltf, NodesTransformAndInstancesGiveOneBlockEach)
{
  // The pyramid's mesh used by two nodes: one moved by (10, 0, 0), one
  // scaled by 2 under a parent turned a quarter about z.
  const std::string gltf = Edited(FormatGltf(Pyramid()),
    [](ojson& j)
    {
      j["nodes"] = ojson::array({ { { "mesh", 0 }, { "translation", { 10, 0, 0 } } },
        { { "rotation", { 0, 0, std::sqrt(0.5), std::sqrt(0.5) } }, { "children", { 2 } } },
        { { "mesh", 0 }, { "scale", { 2, 2, 2 } } } });
      j["scenes"][0]["nodes"] = { 0, 1 };
    });
  const MeshData m = ParseGltf(gltf, "i.gltf", {});
  ASSERT_EQ(m.num_points(), 10u);
  EXPECT_EQ(m.polys.size(), 12u);
  EXPECT_DOUBLE_EQ(m.xyz[3], 11.0); // (1, 0, 0) moved
  // (1, 0, 0) scaled to (2, 0, 0), turned to (0, 2, 0).
  EXPECT_NEAR(m.xyz[15 + 3], 0.0, 1e-12);
  EXPECT_NEAR(m.xyz[15 + 4], 2.0, 1e-12);
  EXPECT_EQ(m.polys.conn[18], 5); // the second block's first triangle
}

TEST(Gltf, PatchMovesPositionsKeepsTheRestAndAveragesInstances)
{
  const std::string gltf = Edited(FormatGltf(Pyramid()),
    [](ojson& j)
    {
      j["nodes"] =
        ojson::array({ { { "mesh", 0 } }, { { "mesh", 0 }, { "translation", { 5, 0, 0 } } } });
      j["scenes"][0]["nodes"] = { 0, 1 };
      j["materials"] = ojson::array({ { { "name", "kept" }, { "extras", { { "x", 1 } } } } });
      j["asset"]["extras"] = { { "owner", "o" } };
    });
  const MeshData m = ParseGltf(gltf, "a.gltf", {});
  std::vector<double> xyz = m.xyz;
  xyz[14] += 0.25; // the apex of the first instance up by 0.25
  xyz[29] += 0.75; // and of the second by 0.75: the shared buffer takes 0.5
  const auto out = PatchGltf(gltf, "a.gltf", "copy.gltf", xyz);
  ASSERT_EQ(out.size(), 1u); // a data: URI is rewritten in place
  EXPECT_EQ(out[0].path, "copy.gltf");
  const MeshData back = ParseGltf(out[0].bytes, "copy.gltf", {});
  EXPECT_DOUBLE_EQ(back.xyz[14], 1.5);
  EXPECT_DOUBLE_EQ(back.xyz[29], 1.5);
  for (std::size_t i = 0; i < 12; ++i)
    EXPECT_EQ(back.xyz[i], m.xyz[i]);
  ojson a = ojson::parse(gltf), b = ojson::parse(out[0].bytes);
  EXPECT_EQ(b["accessors"][0]["max"][2].get<double>(), 1.5);
  EXPECT_EQ(b["materials"], a["materials"]);
  EXPECT_EQ(b["asset"], a["asset"]);
  // Key order kept.
  EXPECT_EQ(b.begin().key(), a.begin().key());
  // Unmoved: the same JSON.
  const auto same = PatchGltf(gltf, "a.gltf", "copy.gltf", m.xyz);
  EXPECT_EQ(ojson::parse(same[0].bytes), a);
  EXPECT_THROW(PatchGltf(gltf, "a.gltf", "copy.gltf", { 1, 2, 3 }), std::invalid_argument);
}

TEST(Gltf, GlbCopyKeepsItsChunks)
{
  const std::string glb = FormatGlb(Pyramid());
  std::vector<double> xyz = Pyramid().xyz;
  xyz[0] = -0.5;
  const auto out = PatchGltf(glb, "p.glb", "q.glb", xyz);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].bytes.substr(0, 4), "glTF");
  EXPECT_EQ(ParseGltf(out[0].bytes, "q.glb", {}).xyz, xyz);
}

TEST(Gltf, HostileFilesAreRefused)
{
  const std::string gltf = FormatGltf(Pyramid());
  auto refused = [](const std::string& bytes, const std::string& what)
  {
    try
    {
      ParseGltf(bytes, "h.gltf", {});
    }
    catch (const InputError& e)
    {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos)
        << e.what() << " (expected: " << what << ")";
      return;
    }
    ADD_FAILURE() << "accepted; expected: " << what;
  };
  refused(Edited(gltf, [](ojson& j) { j["nodes"][0]["children"] = { 0 }; }), "reached twice");
  refused(Edited(gltf, [](ojson& j) { j["buffers"][0]["uri"] = "../outside.bin"; }),
    "not a relative name inside");
  refused(Edited(gltf, [](ojson& j) { j["buffers"][0]["uri"] = "/etc/passwd"; }),
    "not a relative name inside");
  refused(Edited(gltf,
            [](ojson& j) { j["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@"; }),
    "not valid base64");
  refused(
    Edited(gltf, [](ojson& j) { j["accessors"][0]["count"] = 4000000000ULL; }), "over the limit");
  refused(Edited(gltf, [](ojson& j) { j["accessors"][0]["count"] = 6; }), "run past");
  refused(Edited(gltf,
            [](ojson& j)
            {
              j["accessors"][1]["count"] = 3;
              j["accessors"][0]["count"] = 2;
            }),
    "outside its 2 vertices");
  refused(Edited(gltf, [](ojson& j) { j["bufferViews"][0]["byteStride"] = 2; }), "byteStride");
  refused(Edited(gltf, [](ojson& j) { j["nodes"][0]["matrix"] = { 1, 2, 3 }; }), "16 numbers");
  refused(Edited(gltf, [](ojson& j) { j["asset"]["version"] = "1.0"; }), "not glTF 2.0");
  refused(std::string(10000, '['), "nests deeper");
  refused("glTF\x02\0\0\0\xff\xff\0\0", "truncated GLB");
}

TEST(Gltf, QuantizedPositionsAreReadAndWrittenInTheirType)
{
  // KHR_mesh_quantization: the pyramid's positions as 16-bit integers
  // (x 1000), the node scaling them back by 0.001.
  const PolygonMesh p = Pyramid();
  std::string bin;
  for (double v : p.xyz)
  {
    const auto q = static_cast<std::int16_t>(std::lround(v * 1000));
    bin.append(reinterpret_cast<const char*>(&q), 2);
  }
  while (bin.size() % 4)
    bin += '\0';
  const std::size_t positions = bin.size();
  for (Index v : p.conn)
  {
    const auto u = static_cast<std::uint16_t>(v);
    bin.append(reinterpret_cast<const char*>(&u), 2);
  }
  const std::string gltf = Edited(FormatGltf(p),
    [&](ojson& j)
    {
      j["extensionsUsed"] = { "KHR_mesh_quantization" };
      j["extensionsRequired"] = { "KHR_mesh_quantization" };
      j["nodes"][0]["scale"] = { 0.001, 0.001, 0.001 };
      j["accessors"][0]["componentType"] = 5122;
      j["accessors"][0]["min"] = { 0, 0, 0 };
      j["accessors"][0]["max"] = { 1000, 1000, 1000 };
      j["accessors"][1]["componentType"] = 5123;
      j["bufferViews"][0]["byteLength"] = 30;
      j["bufferViews"][1]["byteOffset"] = positions;
      j["bufferViews"][1]["byteLength"] = 2 * p.conn.size();
      j["buffers"][0]["byteLength"] = bin.size();
      j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + Base64Encode(bin);
    });
  const MeshData m = ParseGltf(gltf, "q.gltf", {});
  ASSERT_EQ(m.num_points(), 5u);
  for (std::size_t i = 0; i < m.xyz.size(); ++i)
    EXPECT_NEAR(m.xyz[i], p.xyz[i], 1e-12);
  std::vector<double> xyz = m.xyz;
  xyz[14] = 1.25;  // the apex up: 1250 in the file
  xyz[0] = 0.0004; // 0.4 in the file: rounds to 0
  const auto out = PatchGltf(gltf, "q.gltf", "c.gltf", xyz);
  const MeshData back = ParseGltf(out[0].bytes, "c.gltf", {});
  EXPECT_NEAR(back.xyz[14], 1.25, 1e-12);
  EXPECT_EQ(back.xyz[0], 0.0);
  const ojson j = ojson::parse(out[0].bytes);
  EXPECT_EQ(j["accessors"][0]["componentType"], 5122);
  EXPECT_EQ(j["accessors"][0]["max"][2], 1250);
  EXPECT_TRUE(j["accessors"][0]["max"][2].is_number_integer());
}
