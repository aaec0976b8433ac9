// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMSDM2.h"

#include "domain_check.h"
#include "metrics_params.h"

#include "mesh/array_names.h"

#include "closest_points.h"
#include "geometry/msdm2.h"
#include "mesh/mesh_cleaning.h"
#include "polydata_access.h"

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
  vtkSmartPointer<vtkPolyData> dis;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  meshmark::TriMesh a, b;
  if (!meshmark::CheckDomains(this,
        meshmark::metrics_params::MSDM2(),
        { { "StabilisingConstant", this->StabilisingConstant } }))
    return 0;
  if (!this->GetTriangles(inVec, a, b, dis))
    return 0;
  // A mesh in pieces that meet at coincident vertices (split seams) is
  // measured as the surface it shows: the pieces welded there. Otherwise a
  // seam vertex's curvature would come from its own piece only, and the
  // closest point of a moved vertex could fall on either copy: a plain
  // reordering of such a mesh measured 0.31. A distorted mesh with the
  // reference's triangles (an embedding) is welded where the reference is,
  // each welded vertex at the mean of its copies, so that copies moved
  // apart by a hair do not turn the seam into a border; another mesh is
  // welded where its own vertices coincide. Meshes without coincident
  // vertices are measured as they are.
  std::vector<meshmark::Index> target;
  try
  {
    std::size_t merged = 0;
    meshmark::CoincidentRepresentatives(a.xyz.data(), a.num_vertices(), 0, &merged);
    const bool sameTriangles = a.num_vertices() == b.num_vertices() && a.tri == b.tri;
    if (merged > 0 && sameTriangles)
    {
      a = meshmark::WeldCoincident(a.view(), &target);
      meshmark::TriMesh w;
      w.tri = a.tri;
      w.xyz.assign(a.xyz.size(), 0.0);
      std::vector<double> copies(a.num_vertices(), 0.0);
      for (std::size_t v = 0; v < target.size(); ++v)
        if (target[v] >= 0)
        {
          const auto t = static_cast<std::size_t>(target[v]);
          for (std::size_t k = 0; k < 3; ++k)
            w.xyz[3 * t + k] += b.xyz[3 * v + k];
          copies[t] += 1;
        }
      for (std::size_t t = 0; t < copies.size(); ++t)
        for (std::size_t k = 0; k < 3; ++k)
          w.xyz[3 * t + k] /= copies[t];
      b = std::move(w);
    }
    else if (!sameTriangles)
    {
      const auto weld = [](meshmark::TriMesh& m, std::vector<meshmark::Index>* t)
      {
        std::size_t n = 0;
        meshmark::CoincidentRepresentatives(m.xyz.data(), m.num_vertices(), 0, &n);
        if (n > 0)
          m = meshmark::WeldCoincident(m.view(), t);
      };
      if (merged > 0)
        a = meshmark::WeldCoincident(a.view(), nullptr);
      weld(b, &target);
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "MSDM2: " << e.what());
    return 0;
  }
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
  if (!target.empty())
  {
    // Back to the distorted input's vertices (0 for one no face uses).
    std::vector<double> perInput(target.size(), 0.0);
    for (std::size_t v = 0; v < target.size(); ++v)
      if (target[v] >= 0)
        perInput[v] = local[static_cast<std::size_t>(target[v])];
    local = std::move(perInput);
  }
  arr->SetNumberOfValues(static_cast<vtkIdType>(local.size()));
  std::copy(local.begin(), local.end(), arr->GetPointer(0));
  output->GetPointData()->AddArray(arr);
  return 1;
}
