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
/// |a - b|^2 for three doubles at a and b.
inline double Dist2(const double* a, const double* b)
{
  const double d[3] = { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
  return Dot(d, d);
}
} // namespace meshmark
