// SPDX-License-Identifier: GPL-3.0-or-later
// What the normal-bins kernel's files share (not installed): a normal's
// 2D point in a bin's frame, and the per-vertex search of the embedding
// (its faces, its context and the cost nlopt minimises:
// normal_bins_search.cpp).
#pragma once

#include "normal_bins_watermark.h"

#include <nlopt.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace meshmark::normal_bins_detail
{
inline constexpr double kDeg = M_PI / 180.0;

/// A unit normal's 2D point in bin b's frame.
std::array<double, 2> Map(const double* n, const NormalBinLayout& L, std::size_t b);
/// The frame rotated so that the point (cx, cy) lies on its y axis.
BinFrame Rotated(const BinFrame& f, double cx, double cy);

// One incident face of the vertex being optimised, with what its cost needs.
struct FaceTerm
{
  const double* q1; // the other corners, in the face's cyclic order after P
  const double* q2;
  double original[3];
  int bin = -1;          // marked bin (selected) or -1
  double sign = 0;       // +1 bit 1, -1 bit 0
  double x0 = 0, r0 = 0; // original 2D x and radius
  // An unmarked face that could enter a marked bin: the marked bins it
  // could enter (empty range: none).
  const std::uint16_t* near_begin = nullptr;
  const std::uint16_t* near_end = nullptr;
};

struct SearchContext
{
  const NormalBinLayout* layout;
  const std::vector<std::uint16_t>* all_marked; // the marked bins, in index order
  const NormalBinOptions* options;
  std::vector<FaceTerm> faces;
  double cos_alpha, cos_beta;
  std::vector<double> cos_radius;
  std::size_t evaluations = 0;
  // The point a search starts from and its cost: the optimiser evaluates
  // it again first.
  double start[3] = { 0, 0, 0 };
  double start_cost = 0;

  // Per face, lanes of an even count (the last face repeated): the other
  // corners' coordinates (q1 x, y, z, q2 x, y, z) and, at the point tried,
  // the normal (x, y, z) and its length.
  std::size_t lanes = 0;
  std::vector<double> corners; // 6 lanes-long slices
  std::vector<double> normal;  // 4 slices: x, y, z, length
  // Per face lane, the constraints: the original normal (x, y, z), the
  // least cosine of its turn (alpha unmarked, beta marked), the bin centre
  // (x, y, z; 0 unmarked) and the least cosine to it (the bin's radius;
  // -2 unmarked: no limit).
  std::vector<double> limits;          // 8 slices
  std::vector<std::size_t> near_faces; // unmarked faces that could enter a marked bin
  std::vector<double> cos_centre;
  // The marked faces (indices into faces, in order, an even count: the last
  // repeated), their bins' frames (u x, y, z, v x, y, z) and radii, and
  // scratch for their maps (x, radius).
  std::vector<std::size_t> marked;
  std::size_t marked_faces = 0; // without the repeat
  std::vector<double> frame;    // 7 marked-long slices: u, v, radius
  std::vector<double> map;      // 2 marked-long slices

  // The faces' corners as they are now, into `corners`.
  void LoadCorners()
  {
    const std::size_t L = lanes;
    for (std::size_t k = 0; k < L; ++k)
    {
      const FaceTerm& f = faces[std::min(k, faces.size() - 1)];
      for (int d = 0; d < 3; ++d)
      {
        corners[static_cast<std::size_t>(d) * L + k] = f.q1[d];
        corners[static_cast<std::size_t>(3 + d) * L + k] = f.q2[d];
      }
    }
  }
  // After faces is filled: the lanes, the marked list and their frames.
  void Prepare()
  {
    lanes = faces.size() + faces.size() % 2;
    corners.resize(6 * lanes);
    normal.resize(4 * lanes);
    cos_centre.resize(lanes);
    limits.resize(8 * lanes);
    near_faces.clear();
    for (std::size_t k = 0; k < lanes; ++k)
    {
      const std::size_t i = std::min(k, faces.size() - 1);
      const FaceTerm& f = faces[i];
      for (std::size_t d = 0; d < 3; ++d)
        limits[d * lanes + k] = f.original[d];
      if (f.bin < 0)
      {
        limits[3 * lanes + k] = cos_alpha;
        for (std::size_t d = 0; d < 3; ++d)
          limits[(4 + d) * lanes + k] = 0;
        limits[7 * lanes + k] = -2;
        if (k == i && f.near_begin != f.near_end)
          near_faces.push_back(i);
      }
      else
      {
        const auto b = static_cast<std::size_t>(f.bin);
        limits[3 * lanes + k] = cos_beta;
        for (std::size_t d = 0; d < 3; ++d)
          limits[(4 + d) * lanes + k] = layout->centres[b][d];
        limits[7 * lanes + k] = cos_radius[b];
      }
    }
    marked.clear();
    for (std::size_t i = 0; i < faces.size(); ++i)
      if (faces[i].bin >= 0)
        marked.push_back(i);
    marked_faces = marked.size();
    if (marked.size() % 2)
      marked.push_back(marked.back());
    const std::size_t M = marked.size();
    frame.resize(7 * M);
    map.resize(2 * M);
    for (std::size_t k = 0; k < M; ++k)
    {
      const auto b = static_cast<std::size_t>(faces[marked[k]].bin);
      const BinFrame& fr = layout->frames[b];
      for (std::size_t d = 0; d < 3; ++d)
      {
        frame[d * M + k] = fr.u[d];
        frame[(3 + d) * M + k] = fr.v[d];
      }
      frame[6 * M + k] = layout->radii[b];
    }
    LoadCorners();
  }
};

// A face's candidate list holding only this: every marked bin.
inline constexpr std::uint16_t kAllMarked = 0xFFFF;

/// The cost of the vertex at p (the face normals' distances to their cones).
double Cost(const double* p, SearchContext& s);
/// Cost as nlopt calls it (data: the SearchContext).
double NloptCost(unsigned, const double* x, double*, void* data);
nlopt_algorithm ToNlopt(SimplexAlgorithm a);
} // namespace meshmark::normal_bins_detail
