// SPDX-License-Identifier: GPL-3.0-or-later
// One bench cell: a key and payload derived from the cell's identity, the
// embedding calibrated to the operating point, its distortion, then the BER
// after every attack level of the configuration.
#include "benchmark.h"

#include "attack_protocol.h"
#include "calibration.h"
#include "crypto/keyed_prf.h"
#include "crypto/payload_codec.h"
#include "crypto/stage_key.h"
#include "description/method_description.h"
#include "evaluation_error.h"
#include "formats/text.h"
#include "pipeline.h"
#include "trial_support.h"

#include "vtkAlgorithm.h"
#include "vtkMSDM2.h"
#include "vtkMeshMarkEmbedFilter.h"
#include "vtkMeshMarkErrorObserver.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkMeshMarkWriter.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSurfaceDistance.h"

#include <chrono>
#include <cstdio>
#include <map>

namespace meshmark
{
namespace
{
double Mrms(vtkPolyData* ref, vtkPolyData* dis, int samples, double* hausdorff = nullptr)
{
  vtkNew<vtkSurfaceDistance> d;
  d->SetReferenceData(ref);
  d->SetDistortedData(dis);
  d->SetNumberOfSamples(samples);
  d->Update();
  if (hausdorff)
    *hausdorff = d->GetHausdorff();
  return d->GetMRMS();
}

double Msdm2(vtkPolyData* ref, vtkPolyData* dis)
{
  vtkNew<vtkMSDM2> m;
  m->SetReferenceData(ref);
  m->SetDistortedData(dis);
  m->Update();
  return m->GetMSDM2();
}

// The owner's record of a private method: a temporary file of the cell.
struct TempFile
{
  std::string path;
  TempFile() = default;
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile()
  {
    if (!path.empty())
      std::remove(path.c_str());
  }
};

class CellRun
{
public:
  CellRun(const BenchConfig& c, const BenchCell& x, vtkPolyData* original)
    : C(c)
    , X(x)
    , M(c.methods[x.method])
    , Method(GetMethod(M.method))
    , Point(c.points[x.point])
    , Mesh(trials::Copy(original))
  {
    // Key and payload from the config's seed and the cell's identity only,
    // so that a rerun, any job count and any cell order give the same numbers.
    KeyedStream ks(SeedKey(c.seed), "bench-cell:" + x.id);
    Key.assign(32, '\0');
    for (auto& ch : Key)
      ch = static_cast<char>(ks.NextBelow(256));
    if (!c.key.empty())
      Key = c.key; // the payload still comes from the same stream
    Payload = BitsToHex(ks.Bits(PayloadBits()));
    EmbedParams = { { "key", Key }, { "payload", Payload }, { "bits", std::to_string(c.bits) } };
    if (c.ecc)
      EmbedParams["ecc"] = "true";
    if (!Method.blind)
    {
      Record.path = trials::TempRecordPath();
      EmbedParams["record"] = Record.path;
    }
    for (const auto& kv : M.params)
      EmbedParams[kv.first] = kv.second;
  }

  nlohmann::json Run(const std::string& marked_out)
  {
    nlohmann::json r = { { "id", X.id },
      { "config_hash", C.hash },
      { "method", M.label },
      { "mesh", C.meshes[X.mesh].name },
      { "operating_point", Point.name },
      { "trial", X.trial },
      { "payload", Payload } };
    if (!Embed(r))
      return r;
    if (!marked_out.empty())
    {
      const std::string err = vtkMeshMarkWriter::WritePolyData(Marked, marked_out);
      if (!err.empty())
        throw EvaluationError(EvaluationError::Output, err);
      r["marked_out"] = marked_out;
      return r;
    }
    nlohmann::json attacks = nlohmann::json::array();
    {
      std::string err;
      const double ber = ExtractBer(nullptr, err);
      nlohmann::json row = { { "attack", "none" }, { "level", "" }, { "ber", ber } };
      if (C.ecc)
      {
        row["decoded_ok"] = Decoded;
        row["payload_ok"] = PayloadOk;
      }
      attacks.push_back(row);
    }
    for (const auto& a : C.attacks)
    {
      const AttackSpec* spec = a.name == "chain" ? nullptr : FindAttack(a.name);
      for (const auto& level : a.levels)
      {
        nlohmann::json row = { { "attack", a.name }, { "level", level } };
        try
        {
          if (spec)
            Attack(*spec, level, row);
          else
            Chain(level, row);
        }
        catch (const std::exception& ex)
        {
          row["error"] = ex.what();
        }
        attacks.push_back(row);
      }
    }
    r["attacks"] = attacks;
    return r;
  }

private:
  // The payload's length: with ecc, what the coded raw bits carry.
  std::size_t PayloadBits() const
  {
    return C.ecc ? EccPayloadBits(static_cast<std::size_t>(C.bits))
                 : static_cast<std::size_t>(C.bits);
  }

  // Calibrated to the operating point, then the distortion measured; false
  // (with the error in r) when the calibration fails.
  bool Embed(nlohmann::json& r)
  {
    EmbedStage = MakeStage(Method.EmbedStage(), EmbedParams);
    vtkNew<vtkMeshMarkErrorObserver> errors;
    errors->Watch(EmbedStage);
    EmbedStage->SetInputDataObject(Mesh);
    auto* e = vtkMeshMarkEmbedFilter::SafeDownCast(EmbedStage);
    const auto t0 = std::chrono::steady_clock::now();
    try
    {
      Cal = CalibrateEmbedding(e,
        Mesh,
        Point,
        C.samples,
        [&]
        {
          if (errors->HasError())
            throw std::runtime_error(errors->GetErrors().front());
        });
    }
    catch (const std::exception& ex)
    {
      r["error"] = ex.what();
      return false;
    }
    if (Cal.calibrated_strength > 0)
      r["calibrated_strength"] = Cal.calibrated_strength;
    e->Update();
    Marked = trials::Copy(e->GetOutputDataObject(0));
    double hausdorff = 0;
    const double mrms = Mrms(Mesh, Marked, C.samples, &hausdorff);
    r["strength"] = Cal.strength;
    r["calibration"] = Cal.evaluations;
    r["mrms_percent"] = mrms;
    r["hausdorff_percent"] = hausdorff;
    r["msdm2"] = Point.metric == "msdm2" ? Cal.distortion : Msdm2(Mesh, Marked);
    r["unreached_bits"] = e->GetUnreachedBits();
    r["embed_and_calibrate_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return true;
  }

  // The BER of an extraction from source's output (nullptr: the marked copy);
  // -1 with err set when it fails. Sets Decoded and PayloadOk (with ecc).
  double ExtractBer(vtkAlgorithm* source, std::string& err)
  {
    Decoded = PayloadOk = false;
    std::map<std::string, std::string> xp = { { "key", Key },
      { "bits", std::to_string(C.bits) },
      { "strength", NumberText(Cal.strength) },
      { "expected_payload", Payload } };
    if (C.ecc)
      xp["ecc"] = "true";
    // The embedding's values of the parameters both stages share.
    for (const auto& kv : M.params)
      if (Method.FindParam(kv.first)->use == ParamUse::Both)
        xp[kv.first] = kv.second;
    if (!Method.blind)
    {
      // A private method's stages take the owner's record as "record"; the
      // benchmark measures bits, so extraction never refuses a mesh.
      xp["record"] = Record.path;
      if (Method.FindParam("max_residual"))
        xp["max_residual"] = "100";
    }
    vtkSmartPointer<vtkAlgorithm> xs = MakeStage(Method.ExtractStage(), xp);
    vtkNew<vtkMeshMarkErrorObserver> xe;
    xe->Watch(xs);
    if (source)
      xs->SetInputConnection(source->GetOutputPort());
    else
      xs->SetInputDataObject(Marked);
    xs->Update();
    if (xe->HasError())
    {
      err = xe->GetErrors().front();
      return -1;
    }
    auto* xf = vtkMeshMarkExtractFilter::SafeDownCast(xs);
    Decoded = xf->GetDecodedOk();
    PayloadOk = xf->GetPayloadOk();
    return xf->GetBitErrorRate();
  }

  // The row of an attacked copy (the output of `last`, whose stages the
  // observer watched): its BER, and with ecc whether the payload came back.
  void ReadAttacked(nlohmann::json& row, vtkAlgorithm* last, vtkMeshMarkErrorObserver* ae)
  {
    std::string err;
    if (ae->HasError())
      err = ae->GetErrors().front();
    const double ber = err.empty() ? ExtractBer(last, err) : -1;
    if (!err.empty())
    {
      row["error"] = err;
      return;
    }
    row["ber"] = ber;
    if (C.ecc)
    {
      row["decoded_ok"] = Decoded;
      row["payload_ok"] = PayloadOk;
    }
    row["vertices"] = vtkPolyData::SafeDownCast(last->GetOutputDataObject(0))->GetNumberOfPoints();
  }

  // A chain: its steps connected in order, a seed each.
  void Chain(const std::string& level, nlohmann::json& row)
  {
    std::vector<vtkSmartPointer<vtkAlgorithm>> stages;
    vtkNew<vtkMeshMarkErrorObserver> ae;
    const auto steps = ChainSteps(level);
    for (std::size_t k = 0; k < steps.size(); ++k)
    {
      const AttackSpec* st = FindAttack(steps[k].first);
      const std::uint64_t seed =
        KeyedStream(
          SeedKey(C.seed), "bench-attack:" + X.id + ":chain:" + level + ":" + std::to_string(k))
          .NextU64() >>
        1;
      stages.push_back(MakeStage(st->stage, AttackParams(*st, steps[k].second, seed)));
      ae->Watch(stages.back());
      if (k == 0)
        stages.back()->SetInputDataObject(Marked);
      else
        stages.back()->SetInputConnection(stages[k - 1]->GetOutputPort());
    }
    stages.back()->Update();
    ReadAttacked(row, stages.back(), ae);
  }

  // One level of a protocol attack, its seed from the cell and the level.
  void Attack(const AttackSpec& spec, const std::string& level, nlohmann::json& row)
  {
    const std::uint64_t seed =
      KeyedStream(SeedKey(C.seed), "bench-attack:" + X.id + ":" + spec.name + ":" + level)
        .NextU64() >>
      1;
    if (AttackTakesSeed(spec))
      row["seed"] = seed;
    vtkSmartPointer<vtkAlgorithm> atk = MakeStage(spec.stage, AttackParams(spec, level, seed));
    vtkNew<vtkMeshMarkErrorObserver> ae;
    ae->Watch(atk);
    atk->SetInputDataObject(Marked);
    vtkSmartPointer<vtkPolyData> other;
    TempFile record2;
    if (AttackTakesSecondCopy(spec))
    {
      // Collusion: a second licensee's copy (another payload, the same key
      // and strength), averaged with this one; the BER is against this
      // cell's payload (the other colluder's is symmetric).
      std::map<std::string, std::string> ep2 = EmbedParams;
      ep2["payload"] =
        BitsToHex(KeyedStream(SeedKey(C.seed), "bench-collusion:" + X.id).Bits(PayloadBits()));
      ep2["strength"] = NumberText(Cal.strength);
      if (!Method.blind)
      {
        record2.path = trials::TempRecordPath();
        ep2["record"] = record2.path;
      }
      other = trials::RunStage(MakeStage(Method.EmbedStage(), ep2), Mesh);
      atk->SetInputDataObject(1, other);
    }
    atk->Update();
    ReadAttacked(row, atk, ae);
  }

  const BenchConfig& C;
  const BenchCell& X;
  const BenchMethod& M;
  const MethodDescription& Method;
  const OperatingPoint& Point;
  vtkSmartPointer<vtkPolyData> Mesh, Marked;
  std::string Key, Payload;
  std::map<std::string, std::string> EmbedParams;
  TempFile Record;
  vtkSmartPointer<vtkAlgorithm> EmbedStage;
  Calibration Cal;
  bool Decoded = false, PayloadOk = false; // the last extraction's CRC and payload (with ecc)
};
} // namespace

nlohmann::json RunBenchCell(const BenchConfig& c,
  const BenchCell& x,
  vtkPolyData* original,
  const std::string& marked_out)
{
  return CellRun(c, x, original).Run(marked_out);
}
} // namespace meshmark
