// SPDX-License-Identifier: GPL-3.0-or-later
// The normal-bins reading: each selected bin's centre of mass shift, and
// the faces' bins and bits as arrays.
#include "normal_bins_detail.h"

#include "mesh/array_names.h"

namespace meshmark
{
using namespace normal_bins_detail;
std::vector<std::pair<std::string, std::vector<int>>> FaceBinArrays(
  const std::vector<int>& face_bin,
  const std::vector<std::size_t>& selected,
  std::size_t num_bins)
{
  std::vector<int> bitOf(num_bins, -1);
  for (std::size_t i = 0; i < selected.size(); ++i)
    bitOf[selected[i]] = static_cast<int>(i);
  std::vector<int> bin(face_bin.size()), bit(face_bin.size(), -1);
  for (std::size_t f = 0; f < face_bin.size(); ++f)
  {
    bin[f] = face_bin[f];
    if (face_bin[f] >= 0)
      bit[f] = bitOf[static_cast<std::size_t>(face_bin[f])];
  }
  return { { names::BinId, std::move(bin) }, { names::BitIndex, std::move(bit) } };
}

NormalBinReading NormalBinRead(const TriMeshView& m,
  const NormalBinLayout& L,
  const std::vector<std::size_t>& selected,
  double delta_max)
{
  NormalBinReading r;
  const FaceNormals n = ComputeFaceNormals(m);
  r.face_bin = AssignToBins(n.normal, L.centres, L.radii);
  std::vector<std::size_t> count;
  const auto com = BinCentresOfMass(n, r.face_bin, L, &count);
  for (std::size_t b : selected)
  {
    r.faces.push_back(count[b]);
    r.soft.push_back(count[b] ? (com[b][0] - L.com[b][0]) / delta_max : 0.0);
  }
  return r;
}
} // namespace meshmark
