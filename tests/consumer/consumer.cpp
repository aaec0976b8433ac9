// SPDX-License-Identifier: GPL-3.0-or-later
// Reads a mesh, embeds a 64-bit payload with the geodesic (ProVar) stage of
// an installed MeshMark, extracts it blindly and says whether it matches.
#include "vtkGeodesicEmbed.h"
#include "vtkGeodesicExtract.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPolyData.h"

#include <cstdio>
#include <string>

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::fprintf(stderr, "usage: consumer MESH\n");
    return 2;
  }
  const std::string payload = "0123456789abcdef";
  vtkNew<vtkMeshMarkReader> reader;
  reader->SetFileName(argv[1]);
  vtkNew<vtkMeshSanitize> clean;
  clean->SetInputConnection(reader->GetOutputPort());
  vtkNew<vtkGeodesicEmbed> embed;
  embed->SetInputConnection(clean->GetOutputPort());
  embed->SetVariant(1);
  embed->SetKeyText("consumer key");
  embed->SetPayloadHex(payload.c_str());
  vtkNew<vtkGeodesicExtract> extract;
  extract->SetInputConnection(embed->GetOutputPort());
  extract->SetVariant(1);
  extract->SetKeyText("consumer key");
  extract->SetNumberOfBits(64);
  extract->Update();
  const std::string got = extract->GetPayloadHex();
  std::printf("%lld vertices, embedded %s, read %s\n",
    static_cast<long long>(embed->GetOutput()->GetNumberOfPoints()),
    payload.c_str(),
    got.c_str());
  return got == payload ? 0 : 1;
}
