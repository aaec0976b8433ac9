// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkClusterAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "polydata_access.h"
#include "vtkNew.h"
#include "vtkQuadricClustering.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

#include <cmath>
#include <stdexcept>
#include <string>

vtkStandardNewMacro(vtkClusterAttack);

bool vtkClusterAttack::CheckProperties(const std::string& context)
{
  return meshmark::CheckDomains(this,
    meshmark::attack_params::Cluster(),
    { { "Percent", static_cast<double>(this->Percent) } },
    context);
}

void vtkClusterAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Percent: " << this->Percent << "\n";
}

namespace
{
constexpr double kMaxCells = 1 << 28; // 88 bytes each: 23 GB, this machine's memory
}

void vtkClusterAttack::Attack(vtkPolyData* input,
  const meshmark::TriMesh& mesh,
  vtkPolyData* output)
{
  (void)input;
  vtkNew<vtkPolyData> tris;
  tris->ShallowCopy(meshmark::PolyDataFromTriangles(mesh));
  double b[6];
  tris->GetBounds(b);
  const double target = (1.0 - this->Percent / 100.0) * static_cast<double>(mesh.num_faces());
  // Bisection on the cell size (log scale): bigger cells, fewer faces.
  double lo = std::log(1e-5), hi = std::log(1.0);
  const double diag = std::sqrt(
    (b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  vtkSmartPointer<vtkPolyData> best;
  double bestGap = 1e300;
  for (int it = 0; it < 16 && bestGap > 0.01 * static_cast<double>(mesh.num_faces()); ++it)
  {
    const double h = std::exp(0.5 * (lo + hi)) * diag;
    vtkNew<vtkQuadricClustering> q;
    q->SetInputData(tris);
    q->AutoAdjustNumberOfDivisionsOff();
    int div[3];
    double cells = 1;
    for (int k = 0; k < 3; ++k)
    {
      div[k] =
        static_cast<int>(std::min(1e6, std::max(1.0, std::ceil((b[2 * k + 1] - b[2 * k]) / h))));
      cells *= div[k];
    }
    // vtkQuadricClustering keeps a dense array over the grid: a grid finer
    // than kMaxCells would not fit (and overflows its int count); finer
    // cells than that are not tried.
    if (cells > kMaxCells)
    {
      lo = 0.5 * (lo + hi);
      continue;
    }
    q->SetNumberOfDivisions(div);
    q->Update();
    const double faces = static_cast<double>(q->GetOutput()->GetNumberOfPolys());
    if (std::fabs(faces - target) < bestGap)
    {
      bestGap = std::fabs(faces - target);
      best = q->GetOutput();
    }
    if (faces > target)
      lo = 0.5 * (lo + hi);
    else
      hi = 0.5 * (lo + hi);
  }
  if (!best)
    throw std::runtime_error("vertex clustering: no grid fine enough for " +
                             std::to_string(this->Percent) + " % fits in memory");
  output->ShallowCopy(best);
}
