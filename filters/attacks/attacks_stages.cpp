// SPDX-License-Identifier: GPL-3.0-or-later
// The attacks folder's stages, each parameter bound to its property
// (pipelines/stage_bindings.h; compiled into the pipelines library), with
// the benchmark protocol's attacks each stage makes, in the protocol's order
// (AttackTable and CollusionAttacks, evaluation/attack_protocol.h, are these
// in this order). A new attack: its class files and one block here.
#include "stage_bindings.h"

#include "attacks_params.h"

#include "vtkAverageAttack.h"
#include "vtkClusterAttack.h"
#include "vtkCropAttack.h"
#include "vtkDracoAttack.h"
#include "vtkMeshoptSimplifyAttack.h"
#include "vtkNoiseAttack.h"
#include "vtkQuantizeAttack.h"
#include "vtkRemeshAttack.h"
#include "vtkReorderAttack.h"
#include "vtkSimilarityAttack.h"
#include "vtkSimplifyAttack.h"
#include "vtkSincSmoothAttack.h"
#include "vtkSmoothAttack.h"
#include "vtkSubdivideAttack.h"

namespace meshmark::detail::stage_folders
{
namespace
{
// A protocol attack: its name, the parameter its level sets (nullptr: none),
// the level's unit, the protocol's levels, and a fixed "k=v" parameter.
AttackSpec Attack(const char* name,
  const char* level_param,
  const char* unit,
  const char* levels,
  const char* extra = nullptr)
{
  return { name, level_param, unit, levels, extra, "" };
}
// A deployment attack (not the benchmark protocol's).
AttackSpec AsDeployment(AttackSpec a)
{
  a.deployment = true;
  return a;
}
StageDescription WithAttacks(StageDescription d, std::vector<AttackSpec> attacks)
{
  d.attacks = std::move(attacks);
  return d;
}
// Noise, smoothing and quantization: the points move, the connectivity stays.
void NoiseAndSmoothing(StageFolder& folder)
{
  folder.Add(
    WithAttacks(Stage("noise",
                  "vtkNoiseAttack",
                  "Noise Attack",
                  "benchmark noise: coordinates += A % of the mean vertex-centroid distance",
                  attack_params::Noise()),
      { Attack("noise",
          "amplitude",
          "% of the mean vertex-centroid distance (uniform)",
          "0.05 0.10 0.30 0.50",
          "distribution=uniform"),
        Attack("gnoise",
          "amplitude",
          "% of the mean vertex-centroid distance (Gaussian sigma)",
          "0.05 0.10 0.30 0.50",
          "distribution=gaussian") }),
    Factory<vtkNoiseAttack>(),
    { MM_BIND(vtkNoiseAttack, Amplitude),
      MM_BIND(vtkNoiseAttack, Distribution),
      MM_BIND(vtkNoiseAttack, Seed),
      MM_BIND(vtkNoiseAttack, LevelSeries),
      MM_BIND(vtkNoiseAttack, SeedSeries) });
  folder.Add(
    WithAttacks(Stage("smooth",
                  "vtkSmoothAttack",
                  "Smooth Attack",
                  "benchmark Laplacian smoothing (uniform weights)",
                  attack_params::Smooth()),
      { Attack(
        "smooth", "iterations", "iterations of Laplacian smoothing, lambda 0.1", "5 10 30 50") }),
    Factory<vtkSmoothAttack>(),
    { MM_BIND(vtkSmoothAttack, Iterations), MM_BIND(vtkSmoothAttack, Lambda) });
  folder.Add(
    WithAttacks(Stage("sinc-smooth",
                  "vtkSincSmoothAttack",
                  "Sinc Smooth Attack",
                  "VTK windowed-sinc smoothing",
                  attack_params::SincSmooth()),
      { Attack(
        "sinc", "iterations", "iterations of windowed-sinc smoothing (extra)", "10 20 50") }),
    Factory<vtkSincSmoothAttack>(),
    { MM_BIND(vtkSincSmoothAttack, Iterations), MM_BIND(vtkSincSmoothAttack, PassBand) });
  folder.Add(WithAttacks(Stage("quantize",
                           "vtkQuantizeAttack",
                           "Quantize Attack",
                           "round coordinates to a 2^R grid over the bounding box",
                           attack_params::Quantize()),
               { Attack("quantize", "bits", "bits per axis", "11 10 9 8 7") }),
    Factory<vtkQuantizeAttack>(),
    { MM_BIND(vtkQuantizeAttack, Bits) });
}

// Resampling: the connectivity changes.
void Resampling(StageFolder& folder)
{
  folder.Add(WithAttacks(Stage("simplify",
                           "vtkSimplifyAttack",
                           "Simplify Attack",
                           "edge-collapse simplification removing a percentage of the faces",
                           attack_params::Simplify()),
               { Attack("simplify",
                   "percent",
                   "% of the faces removed (QEM, VTK)",
                   "10 30 50 70 90",
                   "method=qem"),
                 Attack("simplify-lt",
                   "percent",
                   "% of the faces removed (Lindstrom-Turk, CGAL)",
                   "10 30 50 70 90",
                   "method=lindstrom-turk") }),
    Factory<vtkSimplifyAttack>(),
    { MM_BIND(vtkSimplifyAttack, Percent),
      MM_BIND(vtkSimplifyAttack, Method),
      MM_BIND(vtkSimplifyAttack, LevelSeries),
      MM_BIND(vtkSimplifyAttack, SeedSeries) });
  folder.Add(WithAttacks(Stage("cluster",
                           "vtkClusterAttack",
                           "Cluster Attack",
                           "grid vertex clustering removing about a percentage of the faces",
                           attack_params::Cluster()),
               { Attack("cluster",
                 "percent",
                 "target % of the faces removed (grid vertex clustering)",
                 "15 30 50") }),
    Factory<vtkClusterAttack>(),
    { MM_BIND(vtkClusterAttack, Percent),
      MM_BIND(vtkClusterAttack, LevelSeries),
      MM_BIND(vtkClusterAttack, SeedSeries) });
  folder.Add(
    WithAttacks(Stage("subdivide",
                  "vtkSubdivideAttack",
                  "Subdivide Attack",
                  "one subdivision iteration: midpoint, loop or sqrt3",
                  attack_params::Subdivide()),
      { Attack("subdivide", "scheme", "scheme: midpoint, loop or sqrt3", "midpoint sqrt3 loop") }),
    Factory<vtkSubdivideAttack>(),
    { MM_BIND(vtkSubdivideAttack, Scheme) });
  folder.Add(WithAttacks(Stage("remesh",
                           "vtkRemeshAttack",
                           "Remesh Attack",
                           "CGAL isotropic remeshing to a multiple of the mean edge length",
                           attack_params::Remesh()),
               { Attack("remesh",
                 "edge_factor",
                 "target edge length in mean edge lengths (CGAL isotropic)",
                 "1 2") }),
    Factory<vtkRemeshAttack>(),
    { MM_BIND(vtkRemeshAttack, EdgeFactor),
      MM_BIND(vtkRemeshAttack, LevelSeries),
      MM_BIND(vtkRemeshAttack, SeedSeries) });
}

// A cut, and the transforms that change nothing of the shape.
void CutsAndMotions(StageFolder& folder)
{
  folder.Add(
    WithAttacks(Stage("crop",
                  "vtkCropAttack",
                  "Crop Attack",
                  "cut by a random plane removing a percentage of the vertices",
                  attack_params::Crop()),
      { Attack("crop", "percent", "% of the vertices removed by a random plane", "10 30 50") }),
    Factory<vtkCropAttack>(),
    { MM_BIND(vtkCropAttack, Percent),
      MM_BIND(vtkCropAttack, Seed),
      MM_BIND(vtkCropAttack, LevelSeries),
      MM_BIND(vtkCropAttack, SeedSeries) });

  folder.Add(WithAttacks(Stage("similarity",
                           "vtkSimilarityAttack",
                           "Similarity Attack",
                           "random rotation, translation and uniform scale",
                           attack_params::Similarity()),
               { Attack("similarity", nullptr, "none (one random draw per seed)", "-") }),
    Factory<vtkSimilarityAttack>(),
    { MM_BIND(vtkSimilarityAttack, Seed) });
  folder.Add(WithAttacks(Stage("reorder",
                           "vtkReorderAttack",
                           "Reorder Attack",
                           "random permutation of vertex and face order",
                           attack_params::Reorder()),
               { Attack("reorder", nullptr, "none (one random draw per seed)", "-") }),
    Factory<vtkReorderAttack>(),
    { MM_BIND(vtkReorderAttack, Seed) });
}

// What publishing a copy does to it: compression and level of detail.
void Deployment(StageFolder& folder)
{
  folder.Add(
    WithAttacks(Stage("draco",
                  "vtkDracoAttack",
                  "Draco Attack",
                  "Draco compression and decompression, positions quantized to a number of "
                  "bits (draco_encoder -qp BITS, then draco_decoder)",
                  attack_params::Draco()),
      { AsDeployment(Attack("draco",
        "bits",
        "position quantization bits of Draco (encode and decode)",
        "14 12 11 10 8")) }),
    Factory<vtkDracoAttack>(),
    { MM_BIND(vtkDracoAttack, Bits) });
  folder.Add(WithAttacks(Stage("meshopt-simplify",
                           "vtkMeshoptSimplifyAttack",
                           "Meshopt Simplify Attack",
                           "meshoptimizer's simplifier (the library behind gltfpack) keeping a "
                           "percentage of the triangles",
                           attack_params::MeshoptSimplify()),
               { AsDeployment(Attack("meshopt-simplify",
                 "percent",
                 "% of the triangles kept (meshoptimizer)",
                 "90 70 50 30 10")) }),
    Factory<vtkMeshoptSimplifyAttack>(),
    { MM_BIND(vtkMeshoptSimplifyAttack, Percent) });
}

// Collusion: two copies averaged (two inputs).
void Collusion(StageFolder& folder)
{
  {
    auto d = Stage("average",
      "vtkAverageAttack",
      "Average Attack",
      "collusion: two licensees' copies of the same model averaged vertex by vertex",
      attack_params::Average());
    d.inputs = { Port("Input", "a marked copy"),
      Port("Other", "another marked copy of the same model (the same vertices)") };
    d.failure = RunError::Input; // two different models are unusable input
    d.attacks = { Attack("average", "weight", "weight of a second licensee's copy", "0.5") };
    folder.Add(d, Factory<vtkAverageAttack>(), { MM_BIND(vtkAverageAttack, Weight) });
  }
}

} // namespace

void attacks(StageFolder& folder)
{
  NoiseAndSmoothing(folder);
  Resampling(folder);
  CutsAndMotions(folder);
  Deployment(folder);
  Collusion(folder);
}
} // namespace meshmark::detail::stage_folders
