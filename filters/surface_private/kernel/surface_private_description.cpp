// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_private_description.h"

#include "surface_private.h"

namespace meshmark
{
namespace
{
MethodDescription SurfacePrivate()
{
  MethodDescription m;
  m.name = "surface-private";
  m.title = "MeshMark: key-signed smooth bumps of the surface in R patches per bit, read against "
            "the owner's samples of the original (private)";
  m.reference = "after E. Praun, H. Hoppe, A. Finkelstein, Robust mesh watermarking, SIGGRAPH "
                "1999; the patches, weights and reading are MeshMark's";
  m.blind = false;
  m.strength_meaning = "the bumps' peak height along the normal, in % of the bounding-box diagonal";
  m.default_strength = kSurfacePrivateDefaultStrength;
  m.max_strength = kSurfacePrivateMaxStrength;
  m.calibration_ceiling = kSurfacePrivateCalibrationCeiling;
  m.embed_class = "vtkSurfacePrivateEmbed";
  m.extract_class = "vtkSurfacePrivateExtract";
  m.params = {
    RecordParam(),
    { IntegerParam("replicas",
        "Replicas",
        3,
        1,
        64,
        "patches per bit, spread over the surface (a crop removes some, not all); on a mesh too "
        "small for patches of 32 vertices, as layers of N patches over one another"),
      ParamUse::Embed },
    { IntegerParam("samples",
        "Samples",
        256,
        4,
        100000,
        "samples of the original kept per patch in the record (at most)"),
      ParamUse::Embed },
    { NumberParam("max_offset",
        "MaxOffsetPercent",
        1,
        0,
        100,
        "the farthest crossing of a sample's normal line with the suspect that is read (% of the "
        "diagonal)"),
      ParamUse::Extract },
  };
  return m;
}

} // namespace

void method_list::surface_private(std::vector<MethodDescription>& methods)
{
  methods.push_back(SurfacePrivate());
}
} // namespace meshmark
