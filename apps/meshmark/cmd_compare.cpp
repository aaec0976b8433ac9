// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark compare: the distortion of a mesh against a reference (MRMS, Hausdorff, MSDM2).
#include "cmd_support.h"
#include "command.h"

#include "vtkMSDM2.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSurfaceDistance.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>

namespace meshmark::cli
{
namespace
{
int CmdCompare(const Common& o,
  const std::string& reference,
  const std::string& distorted,
  int samples)
{
  Setup(o);
  auto load = [&](const std::string& file)
  {
    Pipeline p = Build("info", { { "input", file } });
    RunPipeline(p, o);
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    pd->ShallowCopy(p.Stage("sanitize")->GetOutputDataObject(0));
    return pd;
  };
  auto ref = load(reference);
  auto dis = load(distorted);
  vtkNew<vtkSurfaceDistance> d;
  d->SetReferenceData(ref);
  d->SetDistortedData(dis);
  d->SetNumberOfSamples(samples);
  d->Update();
  vtkNew<vtkMSDM2> msdm;
  msdm->SetReferenceData(ref);
  msdm->SetDistortedData(dis);
  msdm->Update();
  // A non-finite measure is a failure, never a result.
  for (double v : { msdm->GetMSDM2(),
         d->GetMRMS(),
         d->GetHausdorff(),
         d->GetRmsReferenceToDistorted(),
         d->GetRmsDistortedToReference(),
         d->GetDiagonal() })
    if (!std::isfinite(v))
      throw CliError(kExitFailure,
        "the distortion of " + distorted + " against " + reference +
          " is not a finite number (a failed measurement, or empty or degenerate meshes)");
  nlohmann::json j = { { "reference", reference },
    { "distorted", distorted },
    { "msdm2", msdm->GetMSDM2() },
    { "msdm2_stabilising_constant", msdm->GetStabilisingConstant() },
    { "mrms_percent", d->GetMRMS() },
    { "hausdorff_percent", d->GetHausdorff() },
    { "rms_reference_to_distorted_percent", d->GetRmsReferenceToDistorted() },
    { "rms_distorted_to_reference_percent", d->GetRmsDistortedToReference() },
    { "max_reference_to_distorted_percent", d->GetMaxReferenceToDistorted() },
    { "max_distorted_to_reference_percent", d->GetMaxDistortedToReference() },
    { "reference_diagonal", d->GetDiagonal() },
    { "samples", samples },
    { "version", MESHMARK_VERSION } };
  if (o.json)
    PrintJson(j);
  else
    std::cout << "MRMS " << d->GetMRMS() << " %, Hausdorff " << d->GetHausdorff()
              << " % of the reference's bounding-box diagonal (" << samples
              << " samples per surface); MSDM2 " << msdm->GetMSDM2() << "\n";
  return kExitOk;
}

class CompareCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand(
      "compare", "distortion of a mesh against a reference: MRMS and Hausdorff (Metro-style)");
    Sub->add_option("reference", reference, "the reference (original) mesh")->required();
    Sub->add_option("distorted", distorted, "the distorted (e.g. watermarked) mesh")->required();
    Sub->add_option("--samples", samples, "area-uniform samples per surface (default 200000)")
      ->check(CLI::Range(100, 100000000));
    Sub->add_flag("--json", o.json, "print one JSON object on stdout");
    Sub->add_flag("-q,--quiet", o.quiet, "no progress output");
    Sub->add_option("--threads", o.threads, "worker threads (0 = all cores)");
  }
  int Run() override { return CmdCompare(o, reference, distorted, samples); }
  bool ReadsMeshes() const override { return true; }

private:
  Common o;
  std::string reference, distorted;
  int samples = 200000;
};
} // namespace

std::unique_ptr<Command> MakeCompareCommand()
{
  return std::make_unique<CompareCommand>();
}
} // namespace meshmark::cli
