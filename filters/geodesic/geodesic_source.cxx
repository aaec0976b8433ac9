// SPDX-License-Identifier: GPL-3.0-or-later
#include "geodesic_source.h"

#include "crypto/keyed_prf.h"
#include "geometry/triangle_bvh.h"

#include <cmath>

namespace meshmark
{

std::string SymmetryWarning(const MomentFrame& frame)
{
  const int axis = SymmetryAxis(frame);
  if (axis == 0 || axis == 2)
    return std::string("two principal moments of the mesh are alike (a surface of revolution?): "
                       "its frame may turn freely about e") +
           (axis == 0 ? "1" : "3") +
           ", so the source lies on that axis instead of a key direction (the key still "
           "drives the strips' bits)";
  if (axis == 3)
    return "the three principal moments of the mesh are alike: no direction is defined, the "
           "source may move under small changes of the mesh";
  return {};
}

SourceSearch FindGeodesicSource(const TriMeshView& m,
  const MomentFrame& frame,
  const std::string& key,
  int max_attempts)
{
  KeyedStream stream(key, "geodesic-source-direction");
  SourceSearch r;
  const double* c = frame.centre.data();
  const int axis = SymmetryAxis(frame);
  const bool useAxis = axis == 0 || axis == 2;
  for (int attempt = 1; attempt <= max_attempts; ++attempt)
  {
    auto u = stream.NextUnitVector(); // in the aligned frame
    // On a surface of revolution: the symmetry axis first, key directions
    // only if that line misses (an open mesh with a hole on the axis).
    if (useAxis && attempt == 1)
    {
      u = { 0, 0, 0 };
      u[static_cast<std::size_t>(axis)] = 1;
    }
    double w[3];
    for (int k = 0; k < 3; ++k)
      w[k] = frame.axes[0][static_cast<std::size_t>(k)] * u[0] +
             frame.axes[1][static_cast<std::size_t>(k)] * u[1] +
             frame.axes[2][static_cast<std::size_t>(k)] * u[2];
    // Every triangle is tried (a few milliseconds for a million): the
    // whole line, the farthest crossing, ties to the lowest index.
    double bestT = 0;
    Index bestFace = -1;
    for (std::size_t fi = 0; fi < m.num_faces; ++fi)
    {
      const auto f = static_cast<Index>(fi);
      const Index* t = m.tri + 3 * f;
      double tt;
      if (!LineCrossesTriangle(c, w, m.xyz + 3 * t[0], m.xyz + 3 * t[1], m.xyz + 3 * t[2], tt))
        continue;
      if (bestFace < 0 || std::fabs(tt) > std::fabs(bestT) ||
          (std::fabs(tt) == std::fabs(bestT) && f < bestFace))
      {
        bestT = tt;
        bestFace = f;
      }
    }
    if (bestFace < 0)
      continue;
    r.attempts = attempt;
    r.t = bestT;
    r.source.face = bestFace;
    for (int k = 0; k < 3; ++k)
    {
      r.direction[static_cast<std::size_t>(k)] = w[k];
      r.source.point[static_cast<std::size_t>(k)] = c[k] + bestT * w[k];
    }
    return r;
  }
  throw InputError("geodesic source: no line through the centre met the surface in " +
                   std::to_string(max_attempts) + " key-driven directions");
}
} // namespace meshmark
