// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmark bench CONFIG.json --out DIR`: methods x meshes x operating
// points x trials, each calibrated to its distortion budget, then every
// attack level; resumable, parallel, reproducible from the config's seed.
#pragma once

#include <string>

namespace meshmark
{
struct BenchOptions
{
  std::string config;
  std::string out;
  int jobs = 0; // 0 = one per core
  bool quiet = false;
  bool json = false;
  bool report_only = false; // compute nothing: the reports of the cells done
  std::string rebuild_cell; // a cell's id: embed it again, write its marked mesh
  std::string marked_out;   // where (with rebuild_cell)
};

/// Returns an exit code; throws CliError or EvaluationError.
int RunBench(const BenchOptions& options);
} // namespace meshmark
