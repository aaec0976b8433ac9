// SPDX-License-Identifier: GPL-3.0-or-later
// The speed of surface-private (embed with its record; extract: record,
// registration, the samples' lines) on about 2k, 40k and 400k vertices
// (MESHMARK_BENCH_THREADS threads, default 1). The extraction reads a copy
// in another pose, so registration does its full work.
//   surface_private_bench [--benchmark_filter=...]   (MESHMARK_DATA: fetched meshes)
#include "bench_meshes.h"
#include "vtkSurfacePrivateEmbed.h"
#include "vtkSurfacePrivateExtract.h"

int main(int argc, char** argv)
{
  return meshmark_bench::PrivateMethodMain<vtkSurfacePrivateEmbed, vtkSurfacePrivateExtract>(
    argc, argv, "surface_private", "SurfacePrivate");
}
