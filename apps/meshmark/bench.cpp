// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmark bench`: schedules the cells of the evaluation library's
// benchmark over threads, resumes from cells/, shows progress and prints.
#include "bench.h"
#include "trial_support.h"

#include "benchmark.h"
#include "cli_support.h"
#include "formats/text.h"
#include "mesh/mesh_cleaning.h"
#include "pipeline.h"

#include "vtkMeshSanitize.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>
#include <unistd.h>

namespace meshmark
{
int RunBench(const BenchOptions& opt)
{
  const BenchConfig c = LoadBenchConfig(opt.config);
  if (opt.rebuild_cell.empty())
  {
    if (opt.out.empty())
      throw CliError(kExitUsage, "--out is required: the folder of the cells and reports");
    MakeBenchDir(opt.out);
    MakeBenchDir(opt.out + "/cells");
  }

  const std::vector<BenchCell> cells = ListBenchCells(c);
  auto it = cells.end(); // --rebuild-cell's cell
  if (!opt.rebuild_cell.empty())
  {
    if (opt.marked_out.empty())
      throw CliError(kExitUsage, "--rebuild-cell needs --marked-out FILE");
    it = std::find_if(
      cells.begin(), cells.end(), [&](const BenchCell& x) { return x.id == opt.rebuild_cell; });
    if (it == cells.end())
      throw CliError(kExitUsage,
        "--rebuild-cell: no cell '" + opt.rebuild_cell + "' in " + opt.config +
          " (the ids are the file names under cells/, without .json)");
  }

  // Meshes: read and sanitize once.
  std::map<std::string, vtkSmartPointer<vtkPolyData>> meshes;
  std::map<std::string, nlohmann::json> meshInfo;
  // (Only the cell's mesh for --rebuild-cell.)
  for (const auto& m : c.meshes)
  {
    if (it != cells.end() && m.name != c.meshes[it->mesh].name)
      continue;
    Pipeline p(ShippedPipeline("info"), { { "input", m.path } });
    vtkMeshSanitize::SafeDownCast(p.Stage("sanitize"))->ComputeReportsOn();
    try
    {
      p.Run(false);
    }
    catch (const RunError& e)
    {
      throw CliError(kExitInput, e.what());
    }
    meshes[m.name] = trials::Copy(p.Stage("sanitize")->GetOutputDataObject(0));
    const MeshReport& rep = vtkMeshSanitize::SafeDownCast(p.Stage("sanitize"))->GetOutputReport();
    meshInfo[m.name] = { { "file", m.path },
      { "vertices", rep.vertices },
      { "faces", rep.faces },
      { "closed", rep.closed },
      { "components", rep.components } };
  }

  // --rebuild-cell: one cell's embedding again (deterministic), its marked
  // mesh written out; nothing else is computed or written.
  if (it != cells.end())
  {
    nlohmann::json r = RunBenchCell(c, *it, meshes[c.meshes[it->mesh].name], opt.marked_out);
    if (r.contains("error"))
      throw CliError(kExitFailure, "bench: " + it->id + ": " + r["error"].get<std::string>());
    r.erase("calibration");
    r["mesh_file"] = c.meshes[it->mesh].path;
    if (opt.json)
      PrintJson(r);
    else if (!opt.quiet)
      std::cerr << "bench: wrote " << opt.marked_out << " (" << it->id << ": strength "
                << r["strength"].get<double>() << ", MRMS " << r["mrms_percent"].get<double>()
                << " %, MSDM2 " << r["msdm2"].get<double>() << ")\n";
    return kExitOk;
  }

  // Resume: a cell whose result file exists for this configuration is done.
  std::vector<nlohmann::json> results(cells.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < cells.size(); ++i)
  {
    std::ifstream in(opt.out + "/cells/" + cells[i].id + ".json");
    nlohmann::json r;
    if (in)
    {
      try
      {
        in >> r;
      }
      catch (...)
      {
        r = nullptr;
      }
    }
    if (r.is_object() && r.value("config_hash", std::string()) == c.hash)
      results[i] = r;
    else
      todo.push_back(i);
  }
  // Trial by trial: a run stopped early has every method, mesh and
  // operating point at the same number of trials (the numbers do not
  // depend on the order).
  std::stable_sort(todo.begin(),
    todo.end(),
    [&](std::size_t a, std::size_t b) { return cells[a].trial < cells[b].trial; });
  if (opt.report_only)
    todo.clear();
  const int jobs =
    std::max(1, opt.jobs > 0 ? opt.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  if (!opt.quiet)
    std::cerr << "bench: " << cells.size() << " cells (" << cells.size() - todo.size()
              << " already done), " << jobs << " job(s), results in " << opt.out << "\n";

  std::atomic<std::size_t> next{ 0 }, done{ 0 };
  std::mutex mutex;
  std::string firstError;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&]
  {
    for (;;)
    {
      const std::size_t k = next++;
      if (k >= todo.size())
        return;
      const std::size_t i = todo[k];
      nlohmann::json r;
      try
      {
        r = RunBenchCell(c, cells[i], meshes[c.meshes[cells[i].mesh].name]);
        WriteBenchFile(opt.out + "/cells/" + cells[i].id + ".json", JsonText(r, 1));
      }
      catch (const std::exception& e)
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (firstError.empty())
          firstError = cells[i].id + ": " + e.what();
      }
      results[i] = r;
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j)
    pool.emplace_back(worker);
  const bool tty = isatty(fileno(stderr));
  while (done < todo.size())
  {
    std::this_thread::sleep_for(std::chrono::milliseconds(tty ? 500 : 2000));
    if (opt.quiet)
      continue;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t d = done;
    const int width = 30;
    const int filled = todo.empty() ? width : static_cast<int>(width * d / todo.size());
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    const std::string eta =
      d ? ClockText(el / static_cast<double>(d) * static_cast<double>(todo.size() - d)) : "?";
    std::fprintf(stderr,
      "%sbench [%s] %zu/%zu cells, %s elapsed, ~%s left%s",
      tty ? "\r" : "",
      bar.c_str(),
      d,
      todo.size(),
      ClockText(el).c_str(),
      eta.c_str(),
      tty ? "" : "\n");
  }
  for (auto& t : pool)
    t.join();
  if (!opt.quiet && tty)
    std::fprintf(stderr, "\n");
  if (!firstError.empty())
    throw CliError(kExitFailure, "bench: " + firstError);
  std::size_t failed = 0;
  for (const auto& r : results)
    failed += r.is_object() && r.contains("error") ? 1 : 0;
  // --report-only: the cells done so far (a partial report says so).
  std::vector<nlohmann::json> present;
  for (const auto& r : results)
    if (r.is_object())
      present.push_back(r);
  if (present.empty())
    throw CliError(kExitFailure, "bench: no cell is done yet in " + opt.out + "/cells");

  WriteBenchReports(c, present, meshInfo, opt.out, opt.quiet, cells.size());
  if (opt.json)
    PrintJson({ { "out", opt.out },
      { "cells", cells.size() },
      { "computed", todo.size() },
      { "cells_reported", present.size() },
      { "failed_cells", failed },
      { "schema_version", kJsonSchemaVersion },
      { "report", opt.out + "/report.md" },
      { "results", opt.out + "/results.json" } });
  else if (!opt.quiet)
    std::cerr << "bench: wrote " << opt.out << "/report.md, results.json, results.csv\n";
  // A run in which every cell failed measured nothing.
  if (failed == present.size())
    throw CliError(kExitFailure, "bench: every cell failed (see report.md)");
  return kExitOk;
}
} // namespace meshmark
