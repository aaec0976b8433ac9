// SPDX-License-Identifier: GPL-3.0-or-later
// MeshMark's own parsers (formats/mesh_readers.h, mesh_formats.h) on hostile and exact input.
#include "formats/mesh_formats.h"
#include "formats/mesh_readers.h"

#include <gtest/gtest.h>

#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

using namespace meshmark;

TEST(Formats, OffRoundTripIsExact)
{
  PolygonMesh m;
  m.xyz = { 0.1, 0.2, 0.3, 1.0 / 3.0, 2e-300, -5, 7, 8, 9, 1, 1, 1 };
  m.conn = { 0, 1, 2, 0, 2, 3, 1 };
  m.offsets = { 0, 3, 7 };
  const PolygonMesh r = ParseOff(FormatOff(m), "x.off");
  EXPECT_EQ(r.xyz, m.xyz);
  EXPECT_EQ(r.conn, m.conn);
  EXPECT_EQ(r.offsets, m.offsets);
}

TEST(Formats, OffErrorsNameTheFile)
{
  try
  {
    ParseOff("OFF\n3 1 0\n0 0 0\n1 0 0\n", "broken.off");
    FAIL() << "no error for a truncated OFF";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("broken.off"), std::string::npos);
  }
  EXPECT_THROW(ParseOff("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "x"), InputError);
  EXPECT_THROW(ParseOff("hello world", "x"), InputError);
}

TEST(Formats, JsModule)
{
  const PolygonMesh m =
    ParseJsMesh("exports.positions=[[0,0,0],[1,0,0],[0,1,0.5]];\nexports.cells=[[0,1,2]];", "m.js");
  EXPECT_EQ(m.num_vertices(), 3u);
  EXPECT_EQ(m.num_faces(), 1u);
  EXPECT_DOUBLE_EQ(m.xyz[8], 0.5);
  EXPECT_THROW(
    ParseJsMesh("exports.positions=[[0,0,0]];exports.cells=[[0,1,2]];", "m"), InputError);
}

TEST(Formats, GzipCorruptionIsAnError)
{
  EXPECT_THROW(Gunzip("not gzip at all", "x.gz"), InputError);
}

TEST(Readers, PlyTruncationDetectedInAllLayouts)
{
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n";
  const MeshData a = ParsePly(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "a.ply", {});
  EXPECT_EQ(a.num_points(), 3u);
  EXPECT_EQ(a.polys.size(), 1u);
  EXPECT_THROW(ParsePly(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "a.ply", {}), InputError);
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\n"
                    "property list uchar int vertex_indices\nend_header\n";
  std::string body(12, '\0');
  body.push_back(3);
  body.append(12, '\0');
  EXPECT_NO_THROW(ParsePly(bin + body, "b.ply", {}));
  EXPECT_THROW(ParsePly(bin + body.substr(0, body.size() - 1), "b.ply", {}), InputError);
  EXPECT_THROW(ParsePly("garbage", "c.ply", {}), InputError);
}

TEST(Readers, CountsAreCheckedBeforeAllocating)
{
  // 3 * nv wraps around for this count (the crash the OFF reader had).
  EXPECT_THROW(ParseOff("OFF\n6148914691236517206 1 0\n0 0 0\n", "w.off"), InputError);
  EXPECT_THROW(ParseOff("OFF\n50000000 0 0\n0 0 0\n", "big.off"), InputError);
  ReadLimits small;
  small.max_vertices = 2;
  EXPECT_THROW(ParseOff("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "x.off", small), InputError);
  EXPECT_THROW(ParsePly("ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n0 0 0\n",
                 "p.ply",
                 {}),
    InputError);
}

TEST(Readers, ObjNonFiniteCoordinatesAndBadIndices)
{
  auto parse = [](const std::string& text) { return ParseObj(text, "a.obj", {}); };
  EXPECT_NO_THROW(parse("v 0 0 0\nv 1 2 3\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_NO_THROW(parse("v 0 0 0\nv 1 2 3\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf -3/1 -2/2 -1/3\n"));
  EXPECT_THROW(parse("v 0 0 0\nv inf 2 3\n"), InputError);
  EXPECT_THROW(parse("  v inf inf inf\n"), InputError);
  EXPECT_THROW(parse("v 0 nan 0\n"), InputError);
  EXPECT_THROW(parse("v 0 x 0\n"), InputError);
  EXPECT_THROW(parse("v 0 0\n"), InputError);
  EXPECT_THROW(parse("v 0 0 0\nf 1 2 99999999999999999999\n"), InputError);
  EXPECT_THROW(parse("v 0 0 0\nf 0 1 1\n"), InputError);
  // A negative index counts back from the vertices defined before it.
  EXPECT_THROW(parse("v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n"), InputError);
  EXPECT_THROW(parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/4 2/1 3/1\nvt 0 0\n"), InputError);
  EXPECT_THROW(parse("v 0 0 0\nv 1 0 0\nf 1 2\n"), InputError);
  EXPECT_THROW(parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n"), InputError);
  ReadLimits two;
  two.max_vertices = 2;
  EXPECT_THROW(ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "a.obj", two), InputError);
}

// Two materials, a texture seam (vertex 2 has two texture coordinates),
// quads, a polyline, a point, comments and groups.
const char* const kTexturedObj = "# made by hand\r\nmtllib a.mtl\r\no thing\r\n"
                                 "v 0 0 0\r\nv 1 0 0 1.0\r\nv 1 1 0 0.5 0.5 0.5\r\nv 0 1 0\r\n"
                                 "v 0.5 0.5 1.000000\r\n"
                                 "vt 0 0\r\nvt 1 0\r\nvt 1 1\r\nvt 0 1\r\nvt 0.25 0.75\r\n"
                                 "vn 0 0 -1\r\nvn 0 0 1\r\n"
                                 "g bottom\r\nusemtl red\r\ns 1\r\nf 1/1/1 4/4/1 3/3/1 2/2/1\r\n"
                                 "g top\r\nusemtl blue\r\nf 1/1/2 2/2/2 5/5/2\r\n"
                                 "f 2/2/2 3/5/2 5/5/2 # a seam at 3\r\nusemtl red\r\n"
                                 "f 3/3/2 4/4/2 5/5/2\r\nl 1 5\r\np 4\r\n";

TEST(Readers, ObjOnePointPerVertexLineWithMaterials)
{
  const MeshData m = ParseObj(kTexturedObj, "t.obj", {});
  ASSERT_EQ(m.num_points(), 5u);
  EXPECT_EQ(m.xyz[7], 1.0);
  EXPECT_EQ(m.polys.size(), 4u);
  EXPECT_EQ(m.polys.offsets[1], 4);
  EXPECT_EQ(m.lines.size(), 1u);
  EXPECT_EQ(m.verts.size(), 1u);
  EXPECT_EQ(m.material_names, (std::vector<std::string>{ "red", "blue" }));
  EXPECT_EQ(m.material_ids, (std::vector<int>{ 0, 1, 1, 0 }));
  // Point 3 has two texture coordinates and two normals are used by point
  // 1: neither comes as one value per point.
  EXPECT_TRUE(m.uv.empty());
  EXPECT_TRUE(m.normals.empty());
  const MeshData plain = ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                  "f 1/1 2/2 3/3\n",
    "p.obj",
    {});
  EXPECT_EQ(plain.uv, (std::vector<float>{ 0, 0, 1, 0, 0, 1 }));
  EXPECT_TRUE(plain.material_ids.empty());
}

TEST(Readers, PatchObjReplacesOnlyVertexAndNormalValues)
{
  const std::string in = kTexturedObj;
  std::vector<double> xyz = ParseObj(in, "t.obj", {}).xyz;
  // Unmoved: the same bytes.
  EXPECT_EQ(PatchObj(in, "t.obj", xyz), in);
  // Lift the apex and shift the first vertex.
  xyz[0] = 0.125;
  xyz[14] = 2.0;
  const std::string out = PatchObj(in, "t.obj", xyz);
  EXPECT_EQ(ParseObj(out, "t.obj", {}).xyz, xyz);
  // Line by line: only v lines 1 and 5 and the normal of the top changed;
  // the w and colour values and every other line kept.
  auto lines = [](const std::string& s)
  {
    std::vector<std::string> l;
    std::size_t b = 0;
    for (std::size_t e; (e = s.find('\n', b)) != std::string::npos; b = e + 1)
      l.push_back(s.substr(b, e - b));
    return l;
  };
  const auto a = lines(in), b = lines(out);
  ASSERT_EQ(a.size(), b.size());
  std::vector<std::string> changed;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i])
      changed.push_back(b[i]);
  // The bottom (vn 1) stays flat when its vertex 1 moves in its plane: only
  // the top's normal (vn 2) turns.
  ASSERT_EQ(changed.size(), 3u) << out;
  EXPECT_EQ(changed[0], "v 0.125 0 0\r");
  EXPECT_EQ(changed[1], "v 0.5 0.5 2\r");
  EXPECT_EQ(changed[2].rfind("vn ", 0), 0u);
  EXPECT_EQ(b[12], a[12]); // vn 0 0 -1
  const MeshData back = ParseObj(out, "t.obj", {});
  EXPECT_EQ(back.material_ids, ParseObj(in, "t.obj", {}).material_ids);
  EXPECT_THROW(PatchObj(in, "t.obj", { 1, 2, 3 }), std::invalid_argument);
}

TEST(Readers, ObjCompanionNames)
{
  EXPECT_EQ(ObjMaterialLibraries("mtllib a.mtl  sub/b.mtl\r\nv 0 0 0\n  mtllib c.mtl\n"),
    (std::vector<std::string>{ "a.mtl", "sub/b.mtl", "c.mtl" }));
  EXPECT_EQ(MtlTextureFiles("newmtl x\nKd 1 1 1\nmap_Kd wood.png\r\nmap_Bump -bm 0.5 n.png\n"
                            "bump b.png\nmap_Ks -s 1 1 1\nmap_d -clamp on -imfchan r my alpha.png\n"
                            "# map_Kd no.png\n"),
    (std::vector<std::string>{ "wood.png", "n.png", "b.png", "my alpha.png" }));
}

TEST(Readers, GzipBombIsCapped)
{
  const std::string plain(1 << 20, 'a');
  std::string packed(compressBound(plain.size()), '\0');
  uLongf packedSize = packed.size();
  ASSERT_EQ(compress2(reinterpret_cast<Bytef*>(packed.data()),
              &packedSize,
              reinterpret_cast<const Bytef*>(plain.data()),
              plain.size(),
              9),
    Z_OK);
  packed.resize(packedSize);
  EXPECT_EQ(Gunzip(packed, "a.gz", 1 << 20), plain);
  EXPECT_THROW(Gunzip(packed, "a.gz", (1 << 20) - 1), InputError);
}

TEST(Formats, GzipIsAGzipStreamGunzipReadsAndTheSameBytesGiveTheSameFile)
{
  std::string plain;
  for (int i = 0; i < 5000; ++i)
    plain += std::to_string(i * 7919 % 10007) + " ";
  const std::string packed = Gzip(plain);
  ASSERT_GE(packed.size(), 18u);
  EXPECT_EQ(static_cast<unsigned char>(packed[0]), 0x1f); // the gzip magic
  EXPECT_EQ(static_cast<unsigned char>(packed[1]), 0x8b);
  EXPECT_EQ(packed.substr(4, 4), std::string(4, '\0')); // no time in the header
  EXPECT_LT(packed.size(), plain.size());
  EXPECT_EQ(Gunzip(packed, "a.gz"), plain);
  EXPECT_EQ(Gzip(plain), packed);
  EXPECT_EQ(Gunzip(Gzip(""), "empty.gz"), "");
}

TEST(Readers, PatchPlyReplacesOnlyThePositionsAndNormals)
{
  const std::string header = "ply\nformat ascii 1.0\ncomment kept\nobj_info kept too\n"
                             "element vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nproperty float nx\nproperty float ny\n"
                             "property float nz\nproperty float quality\nelement face 1\n"
                             "property list uchar int vertex_indices\nend_header\n";
  const std::string ascii = header + "0 0 0 0 0 1 7.5\n1 0 0 0 0 1 8.5\n0 1 0 0 0 1 9.5\n3 0 1 2\n";
  const std::vector<double> xyz = { 0.25, 0, 0, 1, 0.5, 0, 0, 1, 0.125 };
  const std::vector<double> n = { 0, 1, 0, 0, 1, 0, 0, 1, 0 };
  EXPECT_EQ(PatchPly(ascii, "a.ply", xyz, n),
    header + "0.25 0 0 0 1 0 7.5\n1 0.5 0 0 1 0 8.5\n0 1 0.125 0 1 0 9.5\n3 0 1 2\n");
  // Without normals given, the file's stay.
  EXPECT_EQ(PatchPly(ascii, "a.ply", xyz, {}),
    header + "0.25 0 0 0 0 1 7.5\n1 0.5 0 0 0 1 8.5\n0 1 0.125 0 0 1 9.5\n3 0 1 2\n");
  // The patched file reads back as the new positions.
  const MeshData m = ParsePly(PatchPly(ascii, "a.ply", xyz, n), "a.ply", ReadLimits());
  EXPECT_EQ(m.xyz, xyz);
  EXPECT_THROW(PatchPly(ascii, "a.ply", { 0, 0, 0 }, {}), std::invalid_argument);
  // Binary, big-endian: the same bytes but the positions'.
  std::string be = "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\n"
                   "property float y\nproperty float z\nproperty uchar tag\nend_header\n";
  const std::string be_header = be;
  be += std::string("\x3f\x80\x00\x00\x40\x00\x00\x00\x40\x40\x00\x00\x2a", 13); // 1 2 3, tag 42
  const std::string patched = PatchPly(be, "b.ply", { 0.5, 2, 3 }, {});
  EXPECT_EQ(
    patched, be_header + std::string("\x3f\x00\x00\x00\x40\x00\x00\x00\x40\x40\x00\x00\x2a", 13));
  // Integer coordinates are not patched.
  const std::string ints = "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\n"
                           "property int y\nproperty int z\nend_header\n1 2 3\n";
  EXPECT_THROW(PatchPly(ints, "c.ply", { 1, 2, 3 }, {}), std::invalid_argument);
}

// The OFF writer's numbers are printf's "%.17g" bytes (the pinned outputs
// were written with it): std::to_chars with a precision, checked against
// snprintf on doubles of every magnitude, sign and kind.
TEST(MeshWriters, RoundTripNumbersArePrintfs)
{
  std::mt19937_64 rng(20261222);
  std::vector<double> values = { 0.0,
    -0.0,
    1.0,
    -1.0,
    0.1,
    1e-300,
    4.9e-324,
    1.7976931348623157e308,
    123456789012345678.0,
    0.30000000000000004,
    1e21,
    1e-5,
    12345.678 };
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> exponent(-320, 308);
  for (int i = 0; i < 200000; ++i)
    values.push_back(unit(rng) * std::pow(10.0, exponent(rng)));
  for (int i = 0; i < 20000; ++i) // bit patterns: subnormals and all
  {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v))
      values.push_back(v);
  }
  for (double v : values)
  {
    std::string got;
    meshmark::AppendRoundTrip(got, v);
    char want[64];
    std::snprintf(want, sizeof want, "%.17g", v);
    ASSERT_EQ(got, std::string(want)) << "bits of " << want;
    ASSERT_EQ(std::strtod(got.c_str(), nullptr), v);
  }
}
