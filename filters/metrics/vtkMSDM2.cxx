// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMSDM2.h"

#include "MeshMarkArrayNames.h"

#include "MeshMarkClosestPoints.h"
#include "MeshMarkPolyDataAccess.h"
#include "msdm2.h"

#include "vtkDoubleArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include <Eigen/Dense>

#include <algorithm>

vtkStandardNewMacro(vtkMSDM2);

void vtkMSDM2::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "StabilisingConstant: " << this->StabilisingConstant << "\n";
  os << indent << "MSDM2: " << this->MSDM2 << "\n";
}

namespace
{
// Closest point on the reference `t` for every vertex of `points`, as a face
// of t and barycentric weights.
meshmark::SurfaceMatch Match(const meshmark::TriMesh& t, const meshmark::TriMesh& points)
{
  const std::size_t n = points.num_vertices();
  meshmark::SurfaceMatch m;
  m.face.resize(n);
  m.weights.resize(3 * n);
  std::vector<meshmark::Index> faceOf(t.num_vertices(), -1);
  for (std::size_t f = 0; f < t.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (faceOf[static_cast<std::size_t>(t.tri[3 * f + k])] < 0)
        faceOf[static_cast<std::size_t>(t.tri[3 * f + k])] = static_cast<meshmark::Index>(f);
  const auto hits = meshmark::ClosestPoints(t).Query(points.xyz);
  for (std::size_t i = 0; i < n; ++i)
  {
    const double* x = &points.xyz[3 * i];
    if (hits[i].distance == 0 && i < t.num_vertices() && faceOf[i] >= 0 && t.xyz[3 * i] == x[0] &&
        t.xyz[3 * i + 1] == x[1] && t.xyz[3 * i + 2] == x[2])
    {
      // An unmoved vertex is matched to itself: coincident vertices (seams)
      // would otherwise make the match ambiguous.
      const meshmark::Index f = faceOf[i];
      m.face[i] = f;
      for (int k = 0; k < 3; ++k)
        m.weights[3 * i + k] = t.tri[3 * f + k] == static_cast<meshmark::Index>(i) ? 1.0 : 0.0;
      continue;
    }
    m.face[i] = hits[i].face;
    for (int k = 0; k < 3; ++k)
      m.weights[3 * i + k] = hits[i].weights[static_cast<std::size_t>(k)];
  }
  return m;
}

double LargestPrincipalExtent(const meshmark::TriMesh& m)
{
  const std::size_t n = m.num_vertices();
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> X(
    m.xyz.data(), static_cast<Eigen::Index>(n), 3);
  const Eigen::RowVector3d mean = X.colwise().mean();
  const Eigen::MatrixXd C = (X.rowwise() - mean).transpose() * (X.rowwise() - mean);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  const Eigen::MatrixXd Y = (X.rowwise() - mean) * es.eigenvectors();
  const Eigen::RowVector3d extent = Y.colwise().maxCoeff() - Y.colwise().minCoeff();
  return extent.maxCoeff();
}
} // namespace

int vtkMSDM2::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkPolyData* dis = vtkPolyData::GetData(inVec[1]);
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  meshmark::TriMesh a, b;
  if (!this->GetTriangles(inVec, a, b))
    return 0;
  // The "largest bounding-box dimension" is taken along the reference's
  // principal axes rather than the coordinate axes, so that rotating both
  // meshes leaves MSDM2 unchanged (for scans aligned with the axes the two
  // agree closely).
  const double dim = LargestPrincipalExtent(a);
  meshmark::Msdm2Options o;
  o.c = this->StabilisingConstant;
  std::vector<double> local;
  this->DistortedToReference =
    meshmark::Msdm2OneWay(a.view(), b.view(), Match(a, b), dim, o, &local);
  this->UpdateProgress(0.5);
  this->ReferenceToDistorted =
    meshmark::Msdm2OneWay(b.view(), a.view(), Match(b, a), dim, o, nullptr);
  this->MSDM2 = 0.5 * (this->DistortedToReference + this->ReferenceToDistorted);
  output->ShallowCopy(dis);
  vtkNew<vtkDoubleArray> arr;
  arr->SetName(meshmark::names::MSDM2Local);
  arr->SetNumberOfValues(static_cast<vtkIdType>(local.size()));
  std::copy(local.begin(), local.end(), arr->GetPointer(0));
  output->GetPointData()->AddArray(arr);
  return 1;
}
