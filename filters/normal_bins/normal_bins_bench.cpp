// SPDX-License-Identifier: GPL-3.0-or-later
// The speed of Benedens' normal bins (the embed filter: E1-E3 and the owner's
// record; the extract filter: record, registration and bins) on about 2k, 40k and 400k vertices
// (MESHMARK_BENCH_THREADS threads, default 1). The extraction reads a copy
// in another pose, so registration does its full work.
//   normal_bins_bench [--benchmark_filter=...]   (MESHMARK_DATA: fetched meshes)
#include "bench_meshes.h"
#include "vtkNormalBinsEmbed.h"
#include "vtkNormalBinsExtract.h"

int main(int argc, char** argv)
{
  return meshmark_bench::PrivateMethodMain<vtkNormalBinsEmbed, vtkNormalBinsExtract>(
    argc, argv, "normal_bins", "NormalBin");
}
