// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkDracoAttack
 * @brief Deployment attack: Draco compression and decompression with the
 * positions quantized to Bits bits (as `draco_encoder -qp Bits` and
 * `draco_decoder`; the vertices and faces come back in Draco's order).
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

#include <string>

class MESHMARKATTACKS_EXPORT vtkDracoAttack : public vtkMeshMarkAttack
{
public:
  static vtkDracoAttack* New();
  vtkTypeMacro(vtkDracoAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Position quantization bits, 8 to 14. Default: 11 (Draco's).
  vtkSetMacro(Bits, int);
  vtkGetMacro(Bits, int);

protected:
  vtkDracoAttack() = default;
  ~vtkDracoAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  bool CheckProperties(const std::string& context) override;

private:
  vtkDracoAttack(const vtkDracoAttack&) = delete;
  void operator=(const vtkDracoAttack&) = delete;
  int Bits = 11;
};
