// SPDX-License-Identifier: GPL-3.0-or-later
#include "normal_bins.h"

#include "crypto/keyed_prf.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace meshmark
{
namespace
{
Direction Normalised(Direction d)
{
  const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  return { d[0] / l, d[1] / l, d[2] / l };
}
} // namespace

double AngleBetween(const Direction& a, const Direction& b)
{
  return std::acos(std::clamp(Dot(a, b), -1.0, 1.0));
}

TriMesh UnitIcosphere(int level)
{
  if (level < 0 || level > 6)
    throw std::invalid_argument("icosahedron level must lie in 0..6");
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Direction> v = { { -1, t, 0 },
    { 1, t, 0 },
    { -1, -t, 0 },
    { 1, -t, 0 },
    { 0, -1, t },
    { 0, 1, t },
    { 0, -1, -t },
    { 0, 1, -t },
    { t, 0, -1 },
    { t, 0, 1 },
    { -t, 0, -1 },
    { -t, 0, 1 } };
  for (auto& p : v)
    p = Normalised(p);
  std::vector<std::array<int, 3>> f = { { 0, 11, 5 },
    { 0, 5, 1 },
    { 0, 1, 7 },
    { 0, 7, 10 },
    { 0, 10, 11 },
    { 1, 5, 9 },
    { 5, 11, 4 },
    { 11, 10, 2 },
    { 10, 7, 6 },
    { 7, 1, 8 },
    { 3, 9, 4 },
    { 3, 4, 2 },
    { 3, 2, 6 },
    { 3, 6, 8 },
    { 3, 8, 9 },
    { 4, 9, 5 },
    { 2, 4, 11 },
    { 6, 2, 10 },
    { 8, 6, 7 },
    { 9, 8, 1 } };
  for (int l = 0; l < level; ++l)
  {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b)
    {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end())
        return it->second;
      const Direction& p = v[static_cast<std::size_t>(a)];
      const Direction& q = v[static_cast<std::size_t>(b)];
      v.push_back(Normalised({ p[0] + q[0], p[1] + q[1], p[2] + q[2] }));
      const int id = static_cast<int>(v.size()) - 1;
      mid[key] = id;
      return id;
    };
    std::vector<std::array<int, 3>> g;
    g.reserve(4 * f.size());
    for (const auto& tri : f)
    {
      const int a = middle(tri[0], tri[1]), b = middle(tri[1], tri[2]), c = middle(tri[2], tri[0]);
      g.push_back({ tri[0], a, c });
      g.push_back({ tri[1], b, a });
      g.push_back({ tri[2], c, b });
      g.push_back({ a, b, c });
    }
    f = std::move(g);
  }
  TriMesh m;
  for (const auto& p : v)
    m.xyz.insert(m.xyz.end(), p.begin(), p.end());
  for (const auto& tri : f)
    m.tri.insert(m.tri.end(), tri.begin(), tri.end());
  return m;
}

std::vector<Direction> IcosahedronCentres(int level)
{
  const TriMesh m = UnitIcosphere(level);
  std::vector<Direction> v(m.num_vertices());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = { m.xyz[3 * i], m.xyz[3 * i + 1], m.xyz[3 * i + 2] };
  return v;
}

std::vector<Direction> SpreadCentres(std::size_t n)
{
  if (n == 0)
    throw std::invalid_argument("at least one bin centre");
  std::vector<Direction> v(n);
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i)
  {
    const double z = n == 1 ? 1.0 : 1 - 2 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    const double phi = golden * static_cast<double>(i);
    v[i] = { r * std::cos(phi), r * std::sin(phi), z };
  }
  return v;
}

std::vector<Direction> KeyCentres(const std::string& key, std::size_t n)
{
  KeyedStream s(key, "normal-bin-centres");
  std::vector<Direction> v(n);
  for (auto& d : v)
    d = s.NextUnitVector();
  return v;
}

std::vector<Direction> BinCentresFor(int layout, int level, std::size_t n, const std::string& key)
{
  switch (layout)
  {
    case 0:
      return IcosahedronCentres(level);
    case 1:
      return SpreadCentres(n);
    case 2:
      if (key.empty())
        throw std::invalid_argument("centres drawn from the key need a key");
      return KeyCentres(key, n);
    default:
      throw std::invalid_argument("unknown bin-centre layout " + std::to_string(layout));
  }
}

std::vector<double> BinRadii(const std::vector<Direction>& c, double requested)
{
  std::vector<double> r(c.size(), requested);
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = 0; j < c.size(); ++j)
      if (i != j)
        r[i] = std::min(r[i], 0.5 * AngleBetween(c[i], c[j]));
  return r;
}

std::vector<int> AssignToBins(const std::vector<double>& d,
  const std::vector<Direction>& c,
  const std::vector<double>& radii,
  const ParallelFor& parallel)
{
  const std::size_t n = d.size() / 3;
  std::vector<int> bin(n, -1);
  std::vector<double> cosr(c.size());
  for (std::size_t b = 0; b < c.size(); ++b)
    cosr[b] = std::cos(radii[b]);
  parallel(0,
    n,
    [&](std::size_t begin, std::size_t end)
    {
      for (std::size_t i = begin; i < end; ++i)
      {
        const Direction x{ d[3 * i], d[3 * i + 1], d[3 * i + 2] };
        for (std::size_t b = 0; b < c.size(); ++b)
          if (Dot(x, c[b]) >= cosr[b])
          {
            bin[i] = static_cast<int>(b); // radii keep bins apart: at most one
            break;
          }
      }
    });
  return bin;
}

BinFrame MakeBinFrame(const Direction& c)
{
  // u: the coordinate axis least aligned with c, made orthogonal to it.
  int k = 0;
  for (int j = 1; j < 3; ++j)
    if (std::fabs(c[static_cast<std::size_t>(j)]) < std::fabs(c[static_cast<std::size_t>(k)]))
      k = j;
  Direction a{ 0, 0, 0 };
  a[static_cast<std::size_t>(k)] = 1;
  const double p = Dot(a, c);
  const Direction u = Normalised({ a[0] - p * c[0], a[1] - p * c[1], a[2] - p * c[2] });
  const Direction v = {
    c[1] * u[2] - c[2] * u[1], c[2] * u[0] - c[0] * u[2], c[0] * u[1] - c[1] * u[0]
  };
  return { u, v };
}

} // namespace meshmark
