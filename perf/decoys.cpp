// SPDX-License-Identifier: GPL-3.0-or-later
#include "decoys.h"

#include "geometry/registration.h"
#include "polydata_access.h"
#include "records/owner_record.h"
#include "surface_private.h"
#include "trace.h"
#include "vtkPolyData.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>

namespace meshmark
{
TriMesh StretchedDecoy(const TriMesh& m, KeyedStream& ks)
{
  Eigen::Vector3d s;
  do
  {
    for (int k = 0; k < 3; ++k)
      s[k] = 0.5 + ks.NextDouble();
  } while (s.maxCoeff() < 1.05 * s.minCoeff());
  Eigen::Quaterniond q(
    ks.NextDouble() - 0.5, ks.NextDouble() - 0.5, ks.NextDouble() - 0.5, ks.NextDouble() - 0.5);
  if (q.norm() < 1e-6)
    q = Eigen::Quaterniond::Identity();
  q.normalize();
  const Eigen::Matrix3d Q = q.toRotationMatrix();
  const Eigen::Matrix3d A = Q.transpose() * s.asDiagonal() * Q;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  const std::size_t n = m.num_vertices();
  for (std::size_t i = 0; i < n; ++i)
    c += Eigen::Vector3d(m.xyz[3 * i], m.xyz[3 * i + 1], m.xyz[3 * i + 2]);
  c /= static_cast<double>(std::max<std::size_t>(n, 1));
  TriMesh out = m;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Eigen::Vector3d y =
      c + A * (Eigen::Vector3d(m.xyz[3 * i], m.xyz[3 * i + 1], m.xyz[3 * i + 2]) - c);
    for (int k = 0; k < 3; ++k)
      out.xyz[3 * i + static_cast<std::size_t>(k)] = y[k];
  }
  return out;
}

DecoyRow MakeDecoyRow(const TriMesh& decoy, const nlohmann::json& record, const std::string& key)
{
  DecoyRow row;
  row.shape = SummarizeShape(PolyDataFromTriangles(decoy)).DescriptorJson();
  nlohmann::json body = record;
  body.erase("mac");
  body["registration"] = RegistrationReferenceJson(MakeRegistrationReference(decoy.view()));
  row.record = ResignSurfaceRecord(body.dump(1) + "\n", key);
  return row;
}
} // namespace meshmark
