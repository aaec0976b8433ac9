// SPDX-License-Identifier: GPL-3.0-or-later
#include "attacks_params.h"

#include <string>

namespace meshmark::attack_params
{
namespace
{
Params Plus(Params a, const Params& b)
{
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
} // namespace

Params SeriesParams(const char* example)
{
  return {
    StringParam("level_series",
      "LevelSeries",
      "",
      (std::string("levels as a time series, e.g. \"") + example +
        "\": one time step per level, its time the level itself when the levels increase "
        "(ParaView's time toolbar shows it; else 0, 1, ...; field array AttackLevel)")
        .c_str()),
    StringParam(
      "seed_series", "SeedSeries", "", "the seeds of those time steps, one per level (empty: seed)")
  };
}

Params Common()
{
  return Plus({ SeedParam() }, SeriesParams(""));
}

Params Noise()
{
  return {
    NumberParam("amplitude",
      "Amplitude",
      0.1,
      0,
      100,
      "amplitude A, in % of the mean vertex-centroid distance (the noise's half-width, or its "
      "sigma)"),
    ChoiceParam(
      "distribution", "Distribution", { "uniform", "gaussian" }, "uniform", "the noise's law"),
    SeedParam(),
    StringParam("level_series",
      "LevelSeries",
      "",
      "amplitudes as a time series, e.g. \"0.05 0.10 0.30 0.50\": one time step per "
      "amplitude, its time the amplitude itself when they increase (ParaView's time "
      "toolbar shows it; else 0, 1, ...; field array AttackLevel)"),
    StringParam(
      "seed_series", "SeedSeries", "", "the seeds of those time steps, one per level (empty: seed)")
  };
}

Params Smooth()
{
  return { IntegerParam("iterations", "Iterations", 10, 0, 100000, "number of iterations N"),
    NumberParam("lambda",
      "Lambda",
      0.1,
      0,
      1,
      "step lambda: the share of the way to the neighbours' mean a vertex moves per iteration") };
}

Params SincSmooth()
{
  return { IntegerParam(
             "iterations", "Iterations", 20, 1, 1000, "number of iterations of the filter"),
    NumberParam("pass_band",
      "PassBand",
      0.1,
      0.001,
      2,
      "pass band of the windowed-sinc filter (0 to 2, VTK's: lower smooths more)") };
}

Params Quantize()
{
  return { IntegerParam(
    "bits", "Bits", 9, 1, 30, "bits R per axis: 2^R levels across the bounding box") };
}

Params Simplify()
{
  return Plus({ NumberParam("percent", "Percent", 50, 0, 99.9, "percentage of faces removed"),
                ChoiceParam("method",
                  "Method",
                  { "qem", "lindstrom-turk" },
                  "qem",
                  "Garland-Heckbert QEM (VTK) or Lindstrom-Turk (CGAL)") },
    SeriesParams("10 30 50 70 90"));
}

Params Cluster()
{
  return Plus(
    { NumberParam("percent", "Percent", 30, 1, 99, "target percentage of faces removed") },
    SeriesParams("15 30 50"));
}

Params Subdivide()
{
  return { ChoiceParam(
    "scheme", "Scheme", { "midpoint", "loop", "sqrt3" }, "midpoint", "the subdivision scheme") };
}

Params Remesh()
{
  return Plus({ NumberParam("edge_factor",
                "EdgeFactor",
                1,
                0.5,
                100,
                "target edge length / mean edge length (from 0.5: at most about 4x the faces)") },
    SeriesParams("1 2"));
}

Params Crop()
{
  return Plus(
    { NumberParam("percent", "Percent", 10, 0, 99, "percentage of vertices removed"), SeedParam() },
    SeriesParams("10 30 50"));
}

Params Similarity()
{
  return { SeedParam() };
}

Params Reorder()
{
  return { SeedParam() };
}

Params Draco()
{
  return { IntegerParam(
    "bits", "Bits", 11, 8, 14, "position quantization bits (Draco's default: 11)") };
}

Params MeshoptSimplify()
{
  return { NumberParam("percent", "Percent", 50, 0.1, 100, "percentage of triangles kept") };
}

Params Average()
{
  return { NumberParam(
    "weight", "Weight", 0.5, 0, 1, "weight of the second copy (0.5: the mean)") };
}
} // namespace meshmark::attack_params
