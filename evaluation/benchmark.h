// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmark as a library: a configuration (methods x meshes x
// operating points x trials x attacks), one cell from its identity to a
// result (key and payload derived from the seed and the cell, calibration,
// every attack level, extraction), and the reports (JSON, CSV, markdown,
// plots). `meshmark bench` only schedules cells and prints progress.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calibration.h"

class vtkPolyData;

namespace meshmark
{
struct BenchMethod
{
  std::string label;  // as reported, e.g. "cho-mean-area"
  std::string method; // the method's name (method_description.h)
  /// Embedding parameters by their description's names, checked; those
  /// the extraction shares (ParamUse::Both) are given to it too.
  std::map<std::string, std::string> params;
};

struct AttackRun
{
  std::string name;                // command-line attack name (attack_protocol.h), or "chain"
  std::vector<std::string> levels; // {""} for attacks without a level
  // "chain": each level is a sequence of attacks applied in order, written
  // "simplify:50+noise:0.1+similarity" (each step as `meshmark attack`
  // takes it); every step gets its own seed.
};

/// The steps of a chain's level: (attack, level) pairs. Throws
/// EvaluationError (Usage) for an unknown attack or a missing level.
std::vector<std::pair<std::string, std::string>> ChainSteps(const std::string& chain);

struct BenchMesh
{
  std::string name, path;
};

struct BenchConfig
{
  std::string name;
  std::uint64_t seed = 1;
  int trials = 5;
  int bits = 64;
  bool ecc = false;     // error correction: bits raw bits carry EccPayloadBits(bits)
  int samples = 100000; // MRMS samples per surface
  std::vector<BenchMesh> meshes;
  std::vector<BenchMethod> methods;
  std::vector<OperatingPoint> points;
  std::vector<AttackRun> attacks;
  std::string hash; // of the canonical JSON: cells from another config are recomputed
  std::string key;  // from "key_file": every cell's key (else one derived per cell)
};

/// Reads and checks a configuration (docs/benchmark.md, "The benchmark runner").
/// Throws EvaluationError (Usage, or Input when it cannot be read).
BenchConfig LoadBenchConfig(const std::string& file);

struct BenchCell
{
  std::size_t method, mesh, point;
  int trial;
  std::string id; // unique, a file name
};
/// Every cell of a configuration, in a stable order.
std::vector<BenchCell> ListBenchCells(const BenchConfig& c);

/// Runs one cell on the (sanitized) mesh: the result as saved under
/// cells/ID.json. A cell whose calibration fails has an "error".
/// marked_out: when given, the cell's marked mesh is written there (the
/// same bytes the cell measured, for pictures) and no attack is run.
nlohmann::json RunBenchCell(const BenchConfig& c,
  const BenchCell& cell,
  vtkPolyData* original,
  const std::string& marked_out = "");

/// Writes results.json, results.csv, report.md and plots/ into `dir`.
/// meshInfo: per mesh name, {file, vertices, faces, closed, components}.
/// cells_in_config: how many cells the configuration has (0: as many as
/// given); fewer given make a partial report that says so. Throws
/// EvaluationError (Output).
void WriteBenchReports(const BenchConfig& c,
  const std::vector<nlohmann::json>& cells,
  const std::map<std::string, nlohmann::json>& meshInfo,
  const std::string& dir,
  bool quiet,
  std::size_t cells_in_config = 0);

/// A report or cell file, written atomically; throws EvaluationError (Output).
void WriteBenchFile(const std::string& path, const std::string& text);
/// Creates a folder if missing; throws EvaluationError (Output).
void MakeBenchDir(const std::string& dir);
/// "h:mm:ss".
std::string ClockText(double seconds);
} // namespace meshmark
