// SPDX-License-Identifier: GPL-3.0-or-later
// The kernels' one small 3-vector: std::array<double, 3> with the few
// operations they need, each written out component by component (so the
// rounding, and with it every output byte, does not depend on a library's
// vectorisation). Points stored interleaved (x y z per vertex) are read
// with At; raw pointers to three doubles have their own Dot and Dist2.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace meshmark
{
using Vec3 = std::array<double, 3>;

/// Point i of an interleaved coordinate array (xyz[3 i .. 3 i + 2]).
inline Vec3 At(const double* xyz, std::int64_t i)
{
  return { xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2] };
}
/// Componentwise a + b, a - b, and a scaled by s.
inline Vec3 operator+(const Vec3& a, const Vec3& b)
{
  return { a[0] + b[0], a[1] + b[1], a[2] + b[2] };
}
inline Vec3 operator-(const Vec3& a, const Vec3& b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
inline Vec3 operator*(const Vec3& a, double s)
{
  return { a[0] * s, a[1] * s, a[2] * s };
}
/// a . b, summed in index order.
inline double Dot(const Vec3& a, const Vec3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
/// The same for three doubles at a and b.
inline double Dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
/// a x b (right-handed).
inline Vec3 Cross(const Vec3& a, const Vec3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
/// |a|, as sqrt(a . a).
inline double Norm(const Vec3& a)
{
  return std::sqrt(Dot(a, a));
}
/// v turned by the shortest rotation that takes the direction of `from` to
/// that of `to`; v itself when either is zero or they are opposite (no
/// shortest rotation). A normal turned with the surface it stands for.
inline Vec3 TurnedWith(const Vec3& v, const Vec3& from, const Vec3& to)
{
  const double la = Norm(from), lb = Norm(to);
  if (!(la > 0) || !(lb > 0))
    return v;
  const Vec3 a = from * (1 / la), b = to * (1 / lb);
  const double d = Dot(a, b);
  if (d <= -1 + 1e-12)
    return v;
  // R v = v + c x v + c x (c x v) / (1 + d), c = a x b.
  const Vec3 c = Cross(a, b), cv = Cross(c, v);
  return v + cv + Cross(c, cv) * (1 / (1 + d));
}

/// The inverse of the 3 x 3 matrix m (row-major) into inv; false when m
/// is singular or not finite.
inline bool Inverse3x3(const std::array<double, 9>& m, std::array<double, 9>& inv)
{
  auto e = [&](int r, int c) { return m[static_cast<std::size_t>(3 * r + c)]; };
  const double det = e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1)) -
                     e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0)) +
                     e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0));
  if (!std::isfinite(det) || std::fabs(det) < 1e-300)
    return false;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
    {
      const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
      inv[static_cast<std::size_t>(3 * r + c)] =
        (e(r1, c1) * e(r2, c2) - e(r1, c2) * e(r2, c1)) / det;
    }
  return true;
}

/// |a - b|^2 for three doubles at a and b.
inline double Dist2(const double* a, const double* b)
{
  const double d[3] = { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
  return Dot(d, d);
}
} // namespace meshmark
