// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkNormalBinsEmbed.h"

#include "method_domains.h"

#include "mesh/array_names.h"

#include "formats/mesh_formats.h"
#include "geometry/normal_orientation.h"
#include "geometry/volume_moments.h"
#include "normal_bins_record.h"
#include "records/owner_record.h"

#include "smp_parallel.h"
#include "vtkObjectFactory.h"

#include <cmath>
#include <functional>

vtkStandardNewMacro(vtkNormalBinsEmbed);

bool vtkNormalBinsEmbed::CheckProperties()
{
  return this->Superclass::CheckProperties() &&
         meshmark::CheckMethodDomains(this,
           meshmark::ParamUse::Embed,
           { { "Centres", static_cast<double>(this->Centres) },
             { "NumberOfBins", static_cast<double>(this->NumberOfBins) },
             { "Level", static_cast<double>(this->Level) },
             { "RadiusDegrees", static_cast<double>(this->RadiusDegrees) },
             { "AlphaDegrees", static_cast<double>(this->AlphaDegrees) },
             { "BetaDegrees", static_cast<double>(this->BetaDegrees) },
             { "W1", static_cast<double>(this->W1) },
             { "Iterations", static_cast<double>(this->Iterations) },
             { "Refinements", static_cast<double>(this->Refinements) },
             { "SearchRange", static_cast<double>(this->SearchRange) },
             { "MaxEvaluations", static_cast<double>(this->MaxEvaluations) },
             { "Optimiser", 0, this->Optimiser.c_str() } });
}

vtkNormalBinsEmbed::vtkNormalBinsEmbed()
{
  this->FollowDefaultStrength(nullptr);
}
vtkNormalBinsEmbed::~vtkNormalBinsEmbed() = default;

const char* vtkNormalBinsEmbed::GetMethodName()
{
  return "normal-bins";
}

void vtkNormalBinsEmbed::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Centres: " << this->Centres << "\n";
  os << indent << "Level: " << this->Level << "\n";
  os << indent << "NumberOfBins: " << this->NumberOfBins << "\n";
  os << indent << "RadiusDegrees: " << this->RadiusDegrees << "\n";
  os << indent << "AlphaDegrees: " << this->AlphaDegrees << "\n";
  os << indent << "BetaDegrees: " << this->BetaDegrees << "\n";
  os << indent << "W1: " << this->W1 << "\n";
  os << indent << "Iterations: " << this->Iterations << "\n";
  os << indent << "Refinements: " << this->Refinements << "\n";
  os << indent << "SearchRange: " << this->SearchRange << "\n";
  os << indent << "ReduceRange: " << this->ReduceRange << "\n";
  os << indent << "Optimiser: " << this->Optimiser << "\n";
  os << indent << "MaxEvaluations: " << this->MaxEvaluations << "\n";
  os << indent << "MeanCost: " << this->MeanCost << "\n";
  os << indent << "AreaWeighted: " << this->AreaWeighted << "\n";
  os << indent << "EqualRegions: " << this->EqualRegions << "\n";
  os << indent << "PreferStableBins: " << this->PreferStableBins << "\n";
  os << indent << "AvoidRecordFile: " << this->AvoidRecordFile << "\n";
}

vtkMeshMarkEmbedFilter::EmbedOutput vtkNormalBinsEmbed::EmbedBits(const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  const std::vector<unsigned char>& bits)
{
  using namespace meshmark;
  this->ForgetRecord();
  const std::size_t nv = xyz.size() / 3, nf = tri.size() / 3;
  const TriMeshView view{ xyz.data(), nv, tri.data(), nf };
  // E1: one consistent, outward orientation (the output keeps the input's);
  // beside it, what the record's moments need of the input's triangles.
  OrientationResult orient;
  MomentTopology topology;
  RunBoth(
    SMPConcurrent(),
    [&] { orient = OrientByConnectivity(view); },
    [&] { topology = AnalyseMomentTopology(view); });
  const TriMeshView oriented{ xyz.data(), nv, orient.tri.data(), nf };

  // E2: candidate bins, eligibility, the key's choice.
  const std::vector<Direction> centres = BinCentresFor(
    this->Centres, this->Level, static_cast<std::size_t>(this->NumberOfBins), this->Key);
  const std::vector<double> radii = BinRadii(centres, this->RadiusDegrees * M_PI / 180.0);
  BinEligibility elig;
  elig.prefer_stable = this->PreferStableBins;
  if (!this->AvoidRecordFile.empty())
    ReadRecordBins(ReadFileBytes(this->AvoidRecordFile, kMaxRecordFileBytes),
      elig.avoid_centres,
      elig.avoid_radii);
  // Vertices of one colour group share no face, and the per-face steps
  // are independent: any number of threads gives the same result.
  const meshmark::ParallelFor parallel = meshmark::SMPParallelFor(64);
  NormalBinRecord rec;
  bool relaxed = false;
  rec.layout = MakeNormalBinLayoutFor(bits.size(),
    oriented,
    centres,
    radii,
    this->AreaWeighted,
    this->EqualRegions,
    elig,
    &relaxed,
    parallel);
  // A small or faceted mesh: bins of 1 to 3 faces too, which may leave bits
  // unreached (reported), rather than no mark at all.
  if (relaxed)
    vtkWarningMacro(<< "fewer than " << bits.size() << " bins hold " << elig.min_faces_plain
                    << " faces or more; bins with fewer are used too");
  const std::vector<std::size_t> selected =
    SelectEligibleBins(this->Key, rec.layout.eligible, bits.size());
  this->UpdateProgress(0.2);

  // E3.
  NormalBinOptions& o = rec.options;
  o.delta_max = this->StrengthUsed;
  o.alpha_deg = this->AlphaDegrees;
  o.beta_deg = this->BetaDegrees;
  o.w1 = this->W1;
  o.w2 = 1 - this->W1;
  o.iterations = this->Iterations;
  o.refinements = this->Refinements;
  o.search_range = this->SearchRange;
  o.reduce_range = this->ReduceRange;
  o.algorithm = ParseSimplexAlgorithm(this->Optimiser);
  o.max_evaluations = this->MaxEvaluations;
  o.mean_cost = this->MeanCost;
  NormalBinEmbedResult r = NormalBinEmbed(oriented, rec.layout, selected, bits, o, parallel);
  if (r.unreached > 0)
  {
    std::string which;
    for (std::size_t i = 0; i < bits.size(); ++i)
      if (!(r.shift[i] > 0))
        which += " bit " + std::to_string(i) + " (" +
                 std::to_string(rec.layout.faces[selected[i]]) + " faces)";
    vtkWarningMacro(<< r.unreached << " of " << bits.size()
                    << " bins did not move their centre of mass toward their bit (constraints "
                       "alpha/beta or too few faces):"
                    << which);
  }

  // The owner's record: bins, and the registration reference taken from
  // the watermarked mesh (the copy that is handed out, in the original's
  // pose): an unattacked copy then registers exactly.
  rec.reference =
    MakeRegistrationReference(TriMeshView{ r.xyz.data(), nv, tri.data(), nf }, 1024, &topology);
  rec.equal_regions = this->EqualRegions;
  rec.bits = bits.size();
  rec.vertices = nv;
  rec.faces = nf;
  this->KeepRecord(WriteNormalBinRecord(rec, this->Key));

  EmbedOutput out;
  out.xyz = std::move(r.xyz);
  out.unreached_bits = static_cast<int>(r.unreached);
  out.vertex_bin = std::move(r.vertex_bin);
  out.region_array = meshmark::names::OptimisedBin;
  out.cell_arrays = FaceBinArrays(r.face_bin, selected, centres.size());
  return out;
}
