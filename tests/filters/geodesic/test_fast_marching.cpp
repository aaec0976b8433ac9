// SPDX-License-Identifier: GPL-3.0-or-later
// Fast marching (geometry/fast_marching.h) on real meshes: planar grids, exact
// geodesics (CGAL), refinement.
#include "calibration.h"
#include "cgal/cgal_geodesics.h"
#include "cli_support.h"
#include "geometry/fast_marching.h"
#include "geometry/triangle_bvh.h"
#include "polydata_access.h"
#include "test_support.h"
#include "trace.h"
#include "trial_support.h"
#include "vtkLoopSubdivisionFilter.h"
#include "vtkNew.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <queue>

using namespace meshmark;

namespace
{
TriMesh Load(const std::string& name)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(name));
  TriMesh m;
  EXPECT_EQ(TrianglesFromPolyData(pd, m), "");
  return m;
}

double MeanEdge(const TriMesh& m)
{
  double s = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
    {
      const double* a = &m.xyz[3 * m.tri[3 * f + k]];
      const double* b = &m.xyz[3 * m.tri[3 * f + (k + 1) % 3]];
      s += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
    }
  return s / static_cast<double>(3 * m.num_faces());
}

// Plain Dijkstra over the edges.
std::vector<double> EdgeDijkstra(const TriMesh& m, Index src)
{
  const std::size_t n = m.num_vertices();
  std::vector<std::vector<std::pair<Index, double>>> adj(n);
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
    {
      const Index a = m.tri[3 * f + k], b = m.tri[3 * f + (k + 1) % 3];
      const double* p = &m.xyz[3 * a];
      const double* q = &m.xyz[3 * b];
      const double l = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                 (p[2] - q[2]) * (p[2] - q[2]));
      adj[static_cast<std::size_t>(a)].push_back({ b, l });
      adj[static_cast<std::size_t>(b)].push_back({ a, l });
    }
  std::vector<double> d(n, 1e300);
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> h;
  d[static_cast<std::size_t>(src)] = 0;
  h.push({ 0, src });
  while (!h.empty())
  {
    const auto [dv, v] = h.top();
    h.pop();
    if (dv != d[static_cast<std::size_t>(v)])
      continue;
    for (const auto& [w, l] : adj[static_cast<std::size_t>(v)])
      if (dv + l < d[static_cast<std::size_t>(w)])
      {
        d[static_cast<std::size_t>(w)] = dv + l;
        h.push({ dv + l, w });
      }
  }
  return d;
}

struct ErrorStats
{
  double mean = 0, p99 = 0;
};
ErrorStats RelativeError(const std::vector<double>& d,
  const std::vector<double>& exact,
  double minDist)
{
  std::vector<double> e;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (exact[i] > minDist)
      e.push_back(std::fabs(d[i] - exact[i]) / exact[i]);
  ErrorStats s;
  if (e.empty())
    return s;
  s.mean = std::accumulate(e.begin(), e.end(), 0.0) / static_cast<double>(e.size());
  std::sort(e.begin(), e.end());
  s.p99 = e[static_cast<std::size_t>(0.99 * static_cast<double>(e.size() - 1))];
  return s;
}

SurfacePoint AtVertex(const TriMesh& m, Index v)
{
  SurfacePoint s;
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.tri[3 * f + k] == v)
      {
        s.face = static_cast<Index>(f);
        for (int j = 0; j < 3; ++j)
          s.point[static_cast<std::size_t>(j)] = m.xyz[3 * v + j];
        return s;
      }
  return s;
}
} // namespace

TEST(FastMarching, PlanarGridGivesEuclideanDistances)
{
  // A jittered planar grid: every update is planar, so the error is the
  // scheme's alone.
  TriMesh m;
  const int n = 60;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
    {
      const double jit = 0.2 * std::sin(12.9898 * i + 78.233 * j);
      m.xyz.insert(m.xyz.end(), { i + jit, j - jit * 0.5, 0.0 });
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
    {
      const Index a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.tri.insert(m.tri.end(), { a, b, d, a, d, c });
    }
  SurfacePoint src;
  src.face = 2 * (30 * n + 30);
  const Index* t = &m.tri[static_cast<std::size_t>(3 * src.face)];
  for (int k = 0; k < 3; ++k)
    src.point[static_cast<std::size_t>(k)] =
      (m.xyz[3 * t[0] + k] + m.xyz[3 * t[1] + k] + m.xyz[3 * t[2] + k]) / 3;
  FastMarching fm(m.view());
  const auto d = fm.Distances(src);
  std::vector<double> exact(d.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    exact[i] = std::hypot(m.xyz[3 * i] - src.point[0], m.xyz[3 * i + 1] - src.point[1]);
  const ErrorStats e = RelativeError(d, exact, 5.0);
  std::printf("planar grid: mean relative error %.4f %%, p99 %.4f %%, %zu obtuse angles split\n",
    100 * e.mean,
    100 * e.p99,
    fm.NumSplits());
  EXPECT_LT(e.mean, 0.01);
  for (std::size_t i = 0; i < d.size(); ++i)
    ASSERT_GE(d[i], exact[i] * (1 - 1e-9)); // never shorter than straight
}

class FastMarchingAccuracy : public ::testing::TestWithParam<const char*>
{
};

TEST_P(FastMarchingAccuracy, BeatsTheHeatMethodAgainstExactGeodesics)
{
  const TriMesh m = Load(GetParam());
  const Index src = static_cast<Index>(m.num_vertices() / 3);
  const SurfacePoint s = AtVertex(m, src);
  const auto exact = CgalExactGeodesicDistances(m.view(), s);
  FastMarching fm(m.view());
  const auto ours = fm.Distances(s);
  const auto heat = CgalHeatGeodesicDistances(m.view(), src, false);
  const auto heatId = CgalHeatGeodesicDistances(m.view(), src, true);
  const auto dij = EdgeDijkstra(m, src);
  const double minDist = 5 * MeanEdge(m);
  const ErrorStats eo = RelativeError(ours, exact, minDist),
                   eh = RelativeError(heat, exact, minDist),
                   ei = RelativeError(heatId, exact, minDist),
                   ed = RelativeError(dij, exact, minDist);
  std::printf("%s (%zu vertices, %zu obtuse angles split, %zu unsplit): relative error vs exact, "
              "mean / p99: fast marching %.3f / %.3f %%, heat (direct) %.3f / %.3f %%, heat "
              "(intrinsic Delaunay) %.3f / %.3f %%, edge Dijkstra %.3f / %.3f %%\n",
    GetParam(),
    m.num_vertices(),
    fm.NumSplits(),
    fm.NumUnsplit(),
    100 * eo.mean,
    100 * eo.p99,
    100 * eh.mean,
    100 * eh.p99,
    100 * ei.mean,
    100 * ei.p99,
    100 * ed.mean,
    100 * ed.p99);
  EXPECT_LT(eo.mean, eh.mean);
  EXPECT_LT(eo.mean, ed.mean);
}

INSTANTIATE_TEST_SUITE_P(RealMeshes,
  FastMarchingAccuracy,
  ::testing::Values("armadillo.off", "bunny00.off"),
  [](const auto& info)
  {
    std::string n = info.param;
    return n.substr(0, n.find('.'));
  });

TEST(FastMarching, ErrorFallsUnderLoopRefinement)
{
  // First-order convergence: the same surface point as source on cow.off
  // refined by Loop subdivision, each level against its own exact
  // geodesics.
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  TriMesh base;
  ASSERT_EQ(TrianglesFromPolyData(pd, base), "");
  const double src[3] = { base.xyz[0], base.xyz[1], base.xyz[2] };
  double previous = 1e9;
  vtkSmartPointer<vtkPolyData> level = pd;
  for (int l = 0; l < 3; ++l)
  {
    if (l > 0)
    {
      vtkNew<vtkLoopSubdivisionFilter> loop;
      loop->SetNumberOfSubdivisions(1);
      loop->SetInputData(level);
      loop->Update();
      level = vtkSmartPointer<vtkPolyData>::New();
      level->DeepCopy(loop->GetOutput());
    }
    TriMesh m;
    ASSERT_EQ(TrianglesFromPolyData(level, m), "");
    const TriangleBvh bvh(m.view());
    const ClosestHit h = bvh.Closest(src);
    SurfacePoint s;
    s.face = h.face;
    s.point = h.point;
    const auto exact = CgalExactGeodesicDistances(m.view(), s);
    FastMarching fm(m.view());
    const ErrorStats e = RelativeError(fm.Distances(s), exact, 5 * MeanEdge(m));
    FastMarching direct(m.view(), false);
    const ErrorStats ed = RelativeError(direct.Distances(s), exact, 5 * MeanEdge(m));
    std::printf("cow.off Loop level %d (%zu vertices): fast marching mean relative error %.3f %% "
                "(p99 %.3f %%); without unfolding %.3f %% (p99 %.3f %%)\n",
      l,
      m.num_vertices(),
      100 * e.mean,
      100 * e.p99,
      100 * ed.mean,
      100 * ed.p99);
    EXPECT_LT(e.mean, previous) << "level " << l;
    previous = e.mean;
  }
}
