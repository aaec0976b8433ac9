// SPDX-License-Identifier: GPL-3.0-or-later
#include "trace.h"

#include "crypto/detection.h"
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "description/method_description.h"
#include "formats/mesh_formats.h"
#include "formats/text.h"
#include "geometry/registration.h"
#include "geometry/surface_sampling.h"
#include "geometry/triangle_bvh.h"
#include "pipeline.h"
#include "polydata_access.h"
#include "records/owner_record.h"
#include "trace_index.h"
#include "trial_support.h"
#include "vtkCellArray.h"
#include "vtkIdList.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <sys/stat.h>
#include <tuple>

namespace meshmark
{
std::string ShapeSummary::DescriptorJson() const
{
  // Six significant digits: the samples and the box locate the surface to
  // 1e-6 of its size, far finer than the pose check needs.
  const auto rounded = [](const std::vector<double>& v)
  {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v)
      a.push_back(std::strtod(NumberWithDigits(std::isfinite(x) ? x : 0.0, 6).c_str(), nullptr));
    return a;
  };
  return nlohmann::json{
    { "moments", descriptor }, { "box", rounded(box) }, { "samples", rounded(samples) }
  }.dump();
}

ShapeSummary ShapeSummary::FromJson(const std::string& text)
{
  ShapeSummary s;
  const nlohmann::json j = ParseJsonBounded(text);
  const auto numbers = [](const nlohmann::json& a, bool nan)
  {
    std::vector<double> v;
    if (!a.is_array())
      return v;
    for (const auto& x : a)
    {
      if (x.is_number() && std::isfinite(x.get<double>()))
        v.push_back(x.get<double>());
      else if (nan)
        v.push_back(std::numeric_limits<double>::quiet_NaN());
      else
        return std::vector<double>{};
    }
    return v;
  };
  if (j.is_array())
    s.descriptor = numbers(j, true);
  else if (j.is_object())
  {
    if (j.contains("moments"))
      s.descriptor = numbers(j["moments"], true);
    if (j.contains("box"))
      s.box = numbers(j["box"], false);
    if (j.contains("samples"))
      s.samples = numbers(j["samples"], false);
    if (s.box.size() != 6)
      s.box.clear();
    if (s.samples.size() % 3 != 0 || s.samples.size() > 3 * kPoseSamples)
      s.samples.clear();
  }
  return s;
}

ShapeSummary SummarizeShape(vtkPolyData* mesh, bool samples)
{
  ShapeSummary s;
  if (!mesh)
    return s;
  s.vertices = mesh->GetNumberOfPoints();
  s.faces = mesh->GetNumberOfPolys();
  double b[6];
  mesh->GetBounds(b);
  s.diagonal = std::sqrt(
    (b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  // Area-weighted moments of the triangles (fans of the polygons), about
  // the area centroid.
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  double area = 0;
  vtkCellArray* polys = mesh->GetPolys();
  vtkNew<vtkIdList> ids;
  vtkPoints* pts = mesh->GetPoints();
  for (polys->InitTraversal(); pts && polys->GetNextCell(ids);)
  {
    if (ids->GetNumberOfIds() < 3)
      continue;
    double p0[3];
    pts->GetPoint(ids->GetId(0), p0);
    const Eigen::Vector3d a(p0[0], p0[1], p0[2]);
    for (vtkIdType k = 1; k + 1 < ids->GetNumberOfIds(); ++k)
    {
      double p1[3], p2[3];
      pts->GetPoint(ids->GetId(k), p1);
      pts->GetPoint(ids->GetId(k + 1), p2);
      const Eigen::Vector3d u(p1[0], p1[1], p1[2]), v(p2[0], p2[1], p2[2]);
      const double t = 0.5 * (u - a).cross(v - a).norm();
      const Eigen::Vector3d c = (a + u + v) / 3;
      area += t;
      first += t * c;
      // Second moment of the triangle about the origin (exact for a triangle).
      second += t / 12.0 *
                (9 * c * c.transpose() + a * a.transpose() + u * u.transpose() + v * v.transpose());
    }
  }
  s.area = area;
  if (s.vertices > 0)
    s.box = { b[0], b[2], b[4], b[1], b[3], b[5] };
  TriMesh tri;
  if (samples && area > 0 && TrianglesFromPolyData(mesh, tri).empty())
    s.samples = SampleSurface(tri.view(), kPoseSamples, 0x9057);
  if (area > 0 && s.diagonal > 0)
  {
    const Eigen::Vector3d mean = first / area;
    const Eigen::Matrix3d cov = second / area - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);
    const double sum = ev.sum();
    for (int i = 0; i < 3; ++i)
      s.descriptor.push_back(sum > 0 ? ev[i] / sum : 0);
    s.descriptor.push_back(area / (s.diagonal * s.diagonal));
  }
  return s;
}

std::vector<double> MomentShares(const std::vector<double>& d)
{
  return d.size() == 4 ? std::vector<double>(d.begin(), d.begin() + 3) : std::vector<double>{};
}

double ShapeDistance(const std::vector<double>& a, const std::vector<double>& b)
{
  if (a.size() != b.size() || a.empty())
    return std::numeric_limits<double>::infinity();
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    const double scale = std::max({ std::abs(a[i]), std::abs(b[i]), 1e-3 });
    d = std::max(d, std::abs(a[i] - b[i]) / scale);
  }
  return d;
}

namespace
{
// Bit i of the reference pattern.
bool ReferencePatternBit(std::size_t i)
{
  return i % 2 == 0;
}
} // namespace

std::string ReferencePatternHex(std::size_t n, bool complement)
{
  Bits b(n);
  for (std::size_t i = 0; i < n; ++i)
    b[i] = ReferencePatternBit(i) != complement ? 1 : 0;
  return BitsToHex(b);
}

std::vector<double> StandardizeReading(const std::vector<double>& soft,
  const ReferenceReadings& references)
{
  if (references.pattern.size() != soft.size() || references.complement.size() != soft.size())
    throw std::invalid_argument("the reference readings and the reading differ in size");
  std::vector<double> out(soft.size(), 0.0);
  for (std::size_t i = 0; i < soft.size(); ++i)
  {
    const bool one = ReferencePatternBit(i);
    const double hi = one ? references.pattern[i] : references.complement[i];
    const double lo = one ? references.complement[i] : references.pattern[i];
    if (!std::isfinite(soft[i]) || !std::isfinite(hi) || !std::isfinite(lo))
      continue;
    const double t = 0.5 * (hi + lo), h = 0.5 * (hi - lo);
    out[i] = (soft[i] - t) / std::max(h, 1.0);
  }
  return out;
}

std::string ExtractionOptions(const MethodDescription& m, const std::string& copy_options)
{
  const nlohmann::json all = ParseJsonBounded(copy_options);
  nlohmann::json x = nlohmann::json::object();
  if (!all.is_object())
    return JsonText(x);
  std::set<std::string> names;
  for (const auto& p : m.params)
    if (p.use == ParamUse::Both && !p.written_by_embed)
      names.insert(p.param.name);
  names.insert("bits");
  names.insert("ecc");
  names.insert("merge_points"); // the copies were marked on the welded surface
  for (auto it = all.begin(); it != all.end(); ++it)
    if (names.count(it.key()))
      x[it.key()] = *it;
  return JsonText(x);
}

std::vector<std::vector<double>> ReadSoftValues(const MethodDescription& m,
  const std::string& extraction_options,
  const std::string& key,
  const std::string& record,
  vtkPolyData* mesh,
  bool* ecc)
{
  std::map<std::string, std::string> params = { { "key", key } };
  nlohmann::json o = ParseJsonBounded(extraction_options);
  if (!o.is_object())
    throw std::invalid_argument("the extraction options are not a JSON object");
  // Copies marked with "merge_points" are read as they were marked: with
  // their coincident vertices merged (the sanitizer's own merge).
  const bool merge = o.contains("merge_points") && o["merge_points"] == "true";
  o.erase("merge_points");
  for (auto it = o.begin(); it != o.end(); ++it)
    params[it.key()] = it->is_string() ? it->get<std::string>() : it->dump();
  if (!record.empty())
    params["record"] = record;
  vtkSmartPointer<vtkPolyData> input = trials::Copy(mesh);
  if (merge)
  {
    auto s = MakeStage("sanitize", { { "merge_points", "true" } });
    input = trials::RunStage(s, input);
  }
  auto x = MakeStage(m.ExtractStage(), params);
  trials::RunStage(x, input);
  auto* f = vtkMeshMarkExtractFilter::SafeDownCast(x);
  if (ecc)
    *ecc = f->GetErrorCorrection();
  return f->GetSoftReadings();
}

std::vector<LicenseeScore> ScoreLicensees(const std::vector<std::vector<double>>& given,
  const std::vector<std::pair<std::string, std::string>>& codewords,
  bool ecc,
  const ReferenceReadings& references)
{
  if (given.empty())
    throw std::invalid_argument("no reading to score");
  std::vector<std::vector<double>> standardized;
  if (!references.Empty())
    for (const auto& soft : given)
      standardized.push_back(StandardizeReading(soft, references));
  const auto& readings = references.Empty() ? given : standardized;
  std::vector<SoftAgreementTest> tests;
  for (const auto& soft : readings)
  {
    if (soft.size() != readings.front().size())
      throw std::invalid_argument("readings of different sizes");
    tests.emplace_back(soft, kWeightCap);
  }
  const std::size_t n = readings.front().size();
  std::vector<LicenseeScore> scores;
  for (const auto& lc : codewords)
  {
    const Bits expected = ExpectedRawBits(lc.second, n, ecc);
    LicenseeScore sc;
    sc.licensee = lc.first;
    sc.bits = expected.size();
    sc.readings = readings.size();
    for (std::size_t h = 0; h < readings.size(); ++h)
    {
      const double p = tests[h].PValue(expected);
      if (h > 0 && !(p < sc.p_value))
        continue;
      std::size_t agree = 0;
      for (std::size_t i = 0; i < expected.size(); ++i)
        agree += expected[i] == (readings[h][i] > 0 ? 1 : 0);
      sc.p_value = p;
      sc.agreeing_bits = agree;
    }
    scores.push_back(sc);
  }
  return scores;
}

static std::shared_ptr<const std::vector<double>> CodedDistanceCounts(const std::string& key,
  std::size_t licensees,
  std::size_t raw_bits,
  std::size_t payload);

std::shared_ptr<const std::vector<double>> NeighbourCounts(const std::string& key,
  std::size_t licensees,
  std::size_t raw_bits,
  bool ecc)
{
  const std::size_t payload = ecc ? EccPayloadBits(raw_bits) : raw_bits;
  if (!BeyondReedMuller(licensees, payload))
    return nullptr;
  if (!ecc)
    return std::make_shared<const std::vector<double>>(DistanceCounts(licensees, payload));
  // The coded counts cost an encoding per index: kept for the process (a
  // trace job's worker traces many suspects with the same key).
  static std::mutex lock;
  static std::map<std::tuple<std::string, std::size_t, std::size_t>,
    std::shared_ptr<const std::vector<double>>>
    cache;
  std::lock_guard<std::mutex> hold(lock);
  auto& kept = cache[{ KeyFingerprint(key), licensees, raw_bits }];
  if (!kept)
    kept = CodedDistanceCounts(key, licensees, raw_bits, payload);
  return kept;
}

static std::shared_ptr<const std::vector<double>> CodedDistanceCounts(const std::string& key,
  std::size_t licensees,
  std::size_t raw_bits,
  std::size_t payload)
{
  // Coded: the code and the error correction are linear (the CRC affine),
  // so codewords i and j's coded bits differ as those of c_(i^j) ^ c_0 and
  // of zero do; every such XOR below the next power of two occurs.
  std::size_t span = 1;
  while (span < licensees)
    span *= 2;
  const auto codes = LicenseeCodewords(key, span, payload);
  const Bits zero = ExpectedRawBits(BitsToHex(Bits(payload, 0)), raw_bits, true);
  auto counts = std::make_shared<std::vector<double>>(raw_bits + 1, 0.0);
  for (std::size_t d = 1; d < span; ++d)
  {
    Bits diff(payload);
    for (std::size_t t = 0; t < payload; ++t)
      diff[t] = codes[d][t] ^ codes[0][t];
    const Bits coded = ExpectedRawBits(BitsToHex(diff), raw_bits, true);
    std::size_t w = 0;
    for (std::size_t t = 0; t < raw_bits; ++t)
      w += coded[t] != zero[t];
    (*counts)[w] += 1;
  }
  return counts;
}

double AccusationProbability(const LicenseeScore& s, double hypotheses, double readings)
{
  double f = std::min(1.0, hypotheses * s.p_value);
  if (s.neighbours)
    f = std::max(
      f, HardAccusationBound(s.neighbours.get(), s.bits, s.agreeing_bits, hypotheses, readings));
  return f;
}

TraceCatalogue TraceCatalogue::From(const Registry& r)
{
  const std::string path = r.Path();
  const auto slash = path.rfind('/');
  TraceCatalogue c{ r.Models(),
    r.Licensees(),
    r.Copies(),
    r.References(),
    slash == std::string::npos ? "." : path.substr(0, std::max<std::size_t>(slash, 1)) };
  c.key_fingerprint = r.KeyFingerprint();
  c.registry = path;
  c.head = r.Head().Text();
  c.index = TraceIndex::Build(c);
  return c;
}

nlohmann::json TraceResult::ToJson() const
{
  using nlohmann::json;
  json scoresJson = json::array();
  for (const auto& s : scores)
    scoresJson.push_back({ { "licensee", s.licensee },
      { "model", s.model },
      { "method", s.method },
      { "options", ParseJsonBounded(s.options) },
      { "p_value", s.p_value },
      { "agreeing_bits", s.agreeing_bits },
      { "readings", s.readings },
      { "thresholds", s.references ? "references" : "blind" },
      { "bits", s.bits } });
  json j = { { "suspect", suspect },
    { "suspect_sha256", suspect_sha256 },
    { "registry_head", registry_head },
    { "model", model ? json(*model) : json(nullptr) },
    { "licensee", licensee ? json(*licensee) : json(nullptr) },
    { "false_accusation", false_accusation },
    { "threshold", threshold },
    { "hypotheses", hypotheses },
    { "scores", scoresJson } };
  if (model_distance >= 0)
    j["model_distance"] = model_distance;
  if (ranked > 0)
    j["ranked_by_registration"] = ranked;
  if (!skipped.empty())
    j["skipped"] = skipped;
  return j;
}

namespace
{
// Identification tolerance of the shape descriptor (largest relative
// difference): attacks that keep the shape stay well within it.
constexpr double kModelTolerance = 0.25;
} // namespace

nlohmann::json TraceResult::EvidenceJson(const TraceCatalogue& catalogue) const
{
  using nlohmann::json;
  json j = ToJson();
  j["scores"] = json::array();
  // Every score, not the best five: each is a hypothesis of the bound.
  for (const auto& s : all_scores)
    j["scores"].push_back({ { "licensee", s.licensee },
      { "model", s.model },
      { "method", s.method },
      { "options", ParseJsonBounded(s.options) },
      { "p_value", s.p_value },
      { "agreeing_bits", s.agreeing_bits },
      { "bits", s.bits },
      { "readings", s.readings },
      { "thresholds", s.references ? "references" : "blind" } });
  j["registry"] = catalogue.registry;
  j["registry_head"] = catalogue.head;
  j["registry_key_fingerprint"] = catalogue.key_fingerprint;
  json readingsJson = json::array();
  std::set<std::string> tested;
  for (const auto& rd : readings)
  {
    readingsJson.push_back({ { "method", rd.method },
      { "options", ParseJsonBounded(rd.options) },
      { "key_fingerprint", rd.key_fingerprint },
      { "model", rd.model },
      { "record", rd.record },
      { "record_sha256", rd.record_sha256 },
      { "thresholds", rd.references ? "references" : "blind" },
      { "soft", rd.soft },
      { "licensees", rd.licensees },
      { "hypotheses", rd.hypotheses } });
    if (rd.registration_fit >= 0)
      readingsJson.back()["registration_fit"] = std::isfinite(rd.registration_fit)
                                                  ? nlohmann::json(rd.registration_fit)
                                                  : nlohmann::json("none");
    tested.insert(rd.licensees.begin(), rd.licensees.end());
  }
  j["readings"] = readingsJson;
  // The registry's rows the scores used: the copies of the licensees
  // tested (their codewords), the identified model's row and references.
  json copies = json::array(), models = json::array(), references = json::array();
  for (const auto& c : catalogue.copies)
    if (tested.count(c.licensee))
    {
      json row = c;
      copies.push_back(row);
    }
  for (const auto& m : catalogue.models)
    if (model && m.name == *model)
      models.push_back(m);
  for (const auto& r : catalogue.references)
    if (model && r.model == *model)
      references.push_back(r);
  j["registry_rows"] = {
    { "copies", copies }, { "models", models }, { "reference_readings", references }
  };
  return j;
}

namespace
{
// A record's bytes, if they are what the registry registered.
enum class RecordState
{
  Good,
  Missing,
  Altered
};
// text (if given) receives the bytes of a Good record.
RecordState CheckRecord(const std::string& path,
  const std::string& sha256,
  std::string* text = nullptr)
{
  // A regular file of a record's size at most (a link to a device would
  // be read to the cap).
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) ||
      static_cast<std::uint64_t>(st.st_size) > kMaxRecordFileBytes)
    return RecordState::Missing;
  try
  {
    std::string bytes = ReadFileBytes(path, kMaxRecordFileBytes);
    if (Sha256Hex(bytes) != sha256)
      return RecordState::Altered;
    if (text)
      *text = std::move(bytes);
    return RecordState::Good;
  }
  catch (const InputError&)
  {
    return RecordState::Missing;
  }
}
} // namespace

namespace
{
using trace_detail::Config;
using trace_detail::ConfigCopies;
using trace_detail::Holders;

// The ranking registers onto every 4th reference point (256 of the 1,024 a
// record keeps), with fewer iterations and no wide search of poses; first
// coarsely onto every 32nd (32 points, the pose hypotheses and a few
// iterations), then the kRefinedRanks best in full.
constexpr std::size_t kRankingStride = 4, kCoarseStride = 32, kRefinedRanks = 8;
// Candidates after the best are read only while their fit is within
// kFitRange of the best's and under kUnfit (RMS residual over the inlier
// fraction, of the diagonal: a copy noised by 0.1 % of it fits its model
// to about 1e-3, a crop's inlier fraction doubles it at most at 50 %).
constexpr double kFitRange = 10, kUnfit = 1e-2;

RegistrationOptions CoarseRankingOptions()
{
  RegistrationOptions o;
  o.coarse_iterations = 2;
  o.coarse_stride = 1;
  o.max_iterations = 3;
  o.refined_poses = 1;
  o.retry_residual = std::numeric_limits<double>::infinity();
  return o;
}

struct RankingReference
{
  RegistrationReference reference, coarse; // every kRankingStride-th / kCoarseStride-th point
};

RegistrationOptions RankingOptions()
{
  RegistrationOptions o;
  o.max_iterations = 15;
  o.refined_poses = 1;
  o.retry_residual = std::numeric_limits<double>::infinity();
  o.coarse_stride = 2;
  return o;
}

// The reduced registration references of the records read for ranking, by
// the record's sha256 (authenticated when first read: its bytes hashed to
// the registry's), shared by a process's traces. Null: the record holds
// none that could be used.
class RankingReferences
{
public:
  std::shared_ptr<const RankingReference> Get(const std::string& file, const std::string& sha256)
  {
    {
      std::lock_guard<std::mutex> lock(Mutex);
      const auto it = Cache.find(sha256);
      if (it != Cache.end())
        return it->second;
    }
    std::shared_ptr<const RankingReference> ref = Read(file, sha256);
    if (!ref)
      return ref; // not cached: the file may be mended
    std::lock_guard<std::mutex> lock(Mutex);
    if (Cache.size() >= kMaxCached)
      Cache.clear();
    Cache.emplace(sha256, ref);
    return ref;
  }

private:
  static std::shared_ptr<const RankingReference> Read(const std::string& file,
    const std::string& sha256)
  {
    try
    {
      std::string text;
      if (CheckRecord(file, sha256, &text) != RecordState::Good)
        return nullptr;
      const nlohmann::json j = ParseJsonBounded(text, kMaxRecordDepth);
      RegistrationReference full = ParseRegistrationReference(j.at("registration"));
      CheckRegistrationReference(full);
      const auto reduced = [&](std::size_t stride)
      {
        RegistrationReference r = full;
        r.points.clear();
        for (std::size_t i = 0; 3 * i + 2 < full.points.size(); i += stride)
          r.points.insert(r.points.end(),
            full.points.begin() + static_cast<std::ptrdiff_t>(3 * i),
            full.points.begin() + static_cast<std::ptrdiff_t>(3 * i + 3));
        return r;
      };
      auto ref = std::make_shared<RankingReference>();
      ref->reference = reduced(kRankingStride);
      ref->coarse = reduced(kCoarseStride);
      if (ref->coarse.points.size() < 12)
        return nullptr;
      return ref;
    }
    catch (const std::exception&)
    {
      return nullptr; // not JSON, no reference, impossible values: not ranked
    }
  }
  static constexpr std::size_t kMaxCached = 1 << 16; // ~7 KB each
  std::mutex Mutex;
  std::map<std::string, std::shared_ptr<const RankingReference>> Cache;
};

RankingReferences& SharedRankingReferences()
{
  static RankingReferences r;
  return r;
}

class Tracer
{
public:
  Tracer(const TraceCatalogue& catalogue,
    const std::vector<std::string>& keys,
    TraceResult& r,
    std::size_t candidates)
    : Catalogue(catalogue)
    , R(r)
    , Candidates(candidates)
  {
    for (const auto& k : keys)
      KeyOf.emplace(KeyFingerprint(k), k);
  }

  // The configurations whose key was given; the copies issued under a key
  // not given are skipped (and said so).
  void GroupCopies()
  {
    if (!Catalogue.index)
      OwnIndex = TraceIndex::Build(Catalogue);
    Index = Catalogue.index ? Catalogue.index.get() : OwnIndex.get();
    std::map<std::string, std::size_t> keyless; // fingerprint -> copies without their key
    for (const auto& [config, copies] : Index->configs)
    {
      if (!KeyOf.count(std::get<2>(config)))
      {
        keyless[std::get<2>(config)] += copies.copies;
        continue;
      }
      Configs[config] = &copies;
    }
    for (const auto& k : keyless)
      R.skipped.push_back(std::to_string(k.second) +
                          " copies issued under the key with fingerprint " + k.first +
                          ": not read (give that key file too)");
  }

  // The suspect, read once; its nearest registered shape (the index).
  void ReadSuspect(const std::string& path)
  {
    Suspect = trials::Load(path);
    try
    {
      R.suspect_sha256 = Sha256Hex(ReadFileBytes(path));
    }
    catch (const InputError& e)
    {
      throw RunError(RunError::Input, e.what());
    }
    SuspectShape = SummarizeShape(Suspect, false); // its box; no samples
    Descriptor = SuspectShape.descriptor;
    const auto nearest = Index->shapes.Nearest(Descriptor, 1);
    if (!nearest.empty() && std::isfinite(nearest.front().first))
    {
      R.model_distance = nearest.front().first;
      if (nearest.front().first <= kModelTolerance)
        R.model = nearest.front().second;
    }
  }

  // Every configuration read: a blind one once, a private one with the
  // record of each candidate model.
  void ReadAll()
  {
    for (const auto& [config, copies] : Configs)
    {
      const auto& [method, options, fp] = config;
      const MethodDescription& m = GetMethod(method);
      if (m.blind)
        Extract(m, options, fp, "", "", copies->all, ""); // every licensee of the configuration
      else
        ReadPrivate(m, options, fp, *copies);
    }
  }

  // The scores in order, the false-accusation probability of the best and
  // the accusation; no accusation while a candidate's records all failed
  // their check is an input error (the reading it needed was not made).
  void Conclude(double false_accusation)
  {
    R.hypotheses = Hypotheses + Planned;
    std::sort(R.scores.begin(),
      R.scores.end(),
      [](const LicenseeScore& a, const LicenseeScore& b)
      {
        if (a.p_value != b.p_value)
          return a.p_value < b.p_value;
        return a.licensee < b.licensee;
      });
    if (!R.scores.empty())
    {
      R.false_accusation = FalseAccusation(R.scores.front());
      if (R.false_accusation <= false_accusation)
      {
        R.licensee = R.scores.front().licensee;
        // A private method's accusation names the model whose record read it.
        const std::string& model = R.scores.front().model;
        if (!model.empty())
        {
          R.model = model;
          R.model_distance = ModelDistance.count(model) ? ModelDistance.at(model) : -1;
        }
      }
    }
    if (!R.licensee && !Unreadable.empty())
    {
      std::string names, why;
      for (const auto& u : Unreadable)
        names += (names.empty() ? "" : ", ") + u;
      for (const auto& s : R.skipped)
        why += "; " + s;
      throw RunError(RunError::Input,
        "no owner's record of " + names +
          " could be authenticated against the registry, so the "
          "suspect could not be read with it" +
          why);
    }
  }

private:
  std::string FingerprintOf(const std::string& fp) const
  {
    return fp.empty() ? Catalogue.key_fingerprint : fp;
  }

  // One reading of the suspect, scored against the holders' codewords.
  void Extract(const MethodDescription& m,
    const std::string& options,
    const std::string& fp,
    const std::string& record,
    const std::string& recordSha,
    const Holders& holders,
    const std::string& model)
  {
    bool ecc = false;
    const auto readings = ReadSoftValues(m, options, KeyOf.at(fp), record, Suspect, &ecc);
    std::vector<std::pair<std::string, std::string>> codewords;
    for (const auto& h : holders)
      codewords.push_back({ h.first, h.second.codeword });
    const ReferenceReadings refs = m.blind && R.model
                                     ? References(m, options, fp, readings.front().size())
                                     : ReferenceReadings{};
    TraceReading reading{
      m.name, options, fp, model, record, recordSha, !refs.Empty(), readings, {}, 0
    };
    if (RegistrationFit.count(model))
      reading.registration_fit = RegistrationFit.at(model);
    const auto near = Neighbours(fp, readings.front().size(), ecc);
    for (auto& s : ScoreLicensees(readings, codewords, ecc, refs))
    {
      s.neighbours = near;
      s.method = m.name;
      s.options = options;
      s.model = model;
      s.references = !refs.Empty();
      Hypotheses += s.readings;
      reading.hypotheses += s.readings;
      reading.licensees.push_back(s.licensee);
      R.scores.push_back(s);
    }
    R.readings.push_back(reading);
  }

  // The configuration's distance counts (null within Reed-Muller), for
  // every licensee the registry numbers.
  std::shared_ptr<const std::vector<double>> Neighbours(const std::string& fp,
    std::size_t raw_bits,
    bool ecc)
  {
    auto& c = NeighbourCache[{ fp, raw_bits, ecc }];
    if (!c)
      c = NeighbourCounts(KeyOf.at(fp), Index->licensees, raw_bits, ecc);
    return c;
  }

  // A blind configuration's reading is standardized with the identified
  // model's reference readings under it (the first registered, if several
  // embeddings share the extraction's options), made with the same key.
  ReferenceReadings References(const MethodDescription& m,
    const std::string& options,
    const std::string& fp,
    std::size_t bits) const
  {
    for (const auto& ref : Catalogue.references)
      if (ref.model == *R.model && ref.method == m.name &&
          ExtractionOptions(m, ref.options) == options &&
          FingerprintOf(ref.key_fingerprint) == fp && ref.pattern.size() == bits &&
          ref.complement.size() == bits)
        return { ref.pattern, ref.complement };
    return {};
  }

  // Private: the candidate models, nearest shapes first (the index), read
  // with their records one after the other until the best score so far
  // accuses; every candidate planned counts its licensees as hypotheses,
  // read or not (the readings per extraction as the first one made).
  void ReadPrivate(const MethodDescription& m,
    const std::string& options,
    const std::string& fp,
    const ConfigCopies& copies)
  {
    auto planned = copies.shapes.Nearest(Descriptor, std::max(Candidates, kRankedCandidates));
    const auto add = [&](const std::string& model)
    {
      if (std::none_of(
            planned.begin(), planned.end(), [&](const auto& c) { return c.second == model; }))
        planned.push_back({ ShapeDistance(Descriptor, DescriptorOf(copies, model)), model });
    };
    // Candidates [0, within) are read in turn; those after them only while
    // none could be read (a registration that failed on the way).
    std::size_t within = planned.size();
    if (planned.size() > Candidates) // more models than are read: rank them
    {
      for (const auto& c : copies.shares.Nearest(MomentShares(Descriptor), kRankedCandidates / 2))
        add(c.second);
      const auto poses = PoseCandidates(copies);
      for (const auto& p : poses)
        add(p.first);
      within = RankByRegistration(planned, copies, poses);
    }
    std::size_t perReading = 0; // soft readings per extraction, once known
    bool read = false;
    // The licensees of the candidates from `next` on that may still be read.
    const auto left = [&](std::size_t next)
    {
      std::size_t n = 0;
      for (std::size_t j = next; j < planned.size(); ++j)
        if (j < within || !read)
          n += copies.models.at(planned[j].second).size();
      return n;
    };
    // The hypotheses of the candidates not read yet, and of earlier
    // configurations' candidates left unread.
    std::size_t next = 0;
    auto plan = [&]
    { Planned = left(next) * std::max<std::size_t>(perReading, 1) + PlannedBefore; };
    std::vector<std::string> unreadable;
    for (std::size_t i = 0; i < planned.size(); ++i)
    {
      if (i >= within && read)
        break;
      const std::string& model = planned[i].second;
      const Holders& holders = copies.models.at(model);
      ModelDistance[model] = planned[i].first;
      next = i + 1;
      plan();
      std::string recordSha;
      const std::string record = AuthenticRecord(m, model, holders, recordSha);
      if (record.empty())
      {
        unreadable.push_back(model + " (" + m.name + ")");
        continue;
      }
      try
      {
        const std::size_t before = R.readings.size();
        Extract(m, options, fp, record, recordSha, holders, model);
        if (R.readings.size() > before)
          perReading = std::max(perReading, R.readings.back().soft.size());
        read = true;
      }
      catch (const std::exception& e)
      {
        // Registration against the wrong model's record may fail: that
        // candidate is out, the others stand.
        R.skipped.push_back(m.name + " with the record of " + model + ": " + e.what());
        continue;
      }
      plan();
      if (Accuses())
        break;
    }
    PlannedBefore = Planned;
    // Candidates whose records all failed their check: fatal only when no
    // candidate of the configuration could be read.
    for (const auto& u : unreadable)
      if (read)
        R.skipped.push_back(u + ": no record authenticated, not read");
      else
        Unreadable.push_back(u);
  }

  // The suspect's triangles and registration target, made once (null
  // when it has no faces or volume).
  const RegistrationTarget* Prepared()
  {
    if (!Target)
    {
      Target = std::make_unique<TriMesh>();
      if (TrianglesFromPolyData(Suspect, *Target).empty())
        try
        {
          Registration = std::make_unique<RegistrationTarget>(Target->view());
        }
        catch (const std::exception&)
        {
          // No faces or no volume: no ranking (shape order).
        }
    }
    return Registration.get();
  }

  static std::vector<double> DescriptorOf(const ConfigCopies& copies, const std::string& model)
  {
    const auto it = copies.descriptors.find(model);
    return it != copies.descriptors.end() ? it->second : std::vector<double>{};
  }

  // The models a copy that kept its original's pose would be cut from: the
  // suspect's box within theirs (widened by kPoseTolerance of their
  // diagonal), and at least kPoseOnSurface of their pose samples on the
  // suspect's surface (within that tolerance), at most kPoseCandidates,
  // best first by their pose fit: the RMS distance of the samples on the
  // surface over their fraction, of the diagonal (as RankByRegistration's
  // fit). A crop moves the moments, not the surface left: its model is
  // found however many shapes lie nearer in moments.
  std::map<std::string, double> PoseCandidates(const ConfigCopies& copies)
  {
    constexpr double kPoseTolerance = 5e-3, kPoseOnSurface = 0.25;
    constexpr std::size_t kPoseCandidates = 8;
    const std::vector<double>& sb = SuspectShape.box;
    if (sb.size() != 6 || copies.poses.empty() || !Prepared())
      return {};
    const TriangleBvh& bvh = Registration->Search();
    std::vector<std::pair<double, std::string>> found;
    std::size_t tried = 0, queries = 0;
    for (const auto& p : copies.poses)
    {
      const double diag = std::sqrt((p.box[3] - p.box[0]) * (p.box[3] - p.box[0]) +
                                    (p.box[4] - p.box[1]) * (p.box[4] - p.box[1]) +
                                    (p.box[5] - p.box[2]) * (p.box[5] - p.box[2]));
      const double tol = kPoseTolerance * diag;
      bool inside = diag > 0;
      for (int k = 0; k < 3 && inside; ++k)
        inside = sb[k] >= p.box[k] - tol && sb[k + 3] <= p.box[k + 3] + tol;
      if (!inside)
        continue;
      std::size_t on = 0;
      double ss = 0;
      const std::size_t n = p.samples.size() / 3;
      for (std::size_t i = 0; i < n; ++i)
      {
        const ClosestHit h = bvh.Closest(&p.samples[3 * i], nullptr, 0, &tried);
        // A hostile suspect (a fan of faces around one point) makes every
        // query test most faces: then no pose candidates.
        if (tried > 2000 * ++queries + 100000)
          return {};
        if (h.distance <= tol)
        {
          ++on;
          ss += h.distance * h.distance;
        }
      }
      const double fraction = n ? static_cast<double>(on) / static_cast<double>(n) : 0;
      if (fraction >= kPoseOnSurface)
        found.push_back({ std::sqrt(ss / static_cast<double>(on)) / diag / fraction, p.model });
    }
    std::sort(found.begin(), found.end());
    std::map<std::string, double> out;
    for (std::size_t i = 0; i < found.size() && i < kPoseCandidates; ++i)
      out[found[i].second] = found[i].first;
    return out;
  }

  // The candidates ordered by how well the suspect registers onto each
  // one's record reference (RMS residual over the inlier fraction, of the
  // diagonal, or the pose fit if better; those without a usable record, or
  // onto which it does not register, last, in shape order), cut to the
  // candidates read. The ranking reads no mark: the models read are chosen
  // from the geometry alone, and each one's licensees are hypotheses as
  // before.
  std::size_t RankByRegistration(std::vector<std::pair<double, std::string>>& planned,
    const ConfigCopies& copies,
    const std::map<std::string, double>& poseFit)
  {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<std::shared_ptr<const RankingReference>> refs(planned.size());
    std::vector<double> coarse(planned.size(), kInf), fit(planned.size(), kInf);
    const auto fitOf = [&](const RegistrationReference& ref, const RegistrationOptions& o)
    {
      try
      {
        const RegistrationResult r = RegisterToReference(*Registration, ref, o);
        if (std::isfinite(r.residual) && r.inlier_fraction > 0)
          return r.residual / std::max(r.inlier_fraction, 0.05);
      }
      catch (const std::exception&)
      {
        // Does not register (a degenerate pairing): not ranked.
      }
      return kInf;
    };
    if (Prepared())
      for (std::size_t i = 0; i < planned.size(); ++i)
        for (const auto& h : copies.models.at(planned[i].second))
        {
          if (h.second.record.empty())
            continue;
          refs[i] = SharedRankingReferences().Get(RecordFile(h.second), h.second.record_sha256);
          if (refs[i])
            coarse[i] = fitOf(refs[i]->coarse, CoarseRankingOptions());
          break; // one record per model
        }
    const auto byFit = [&](const std::vector<double>& f)
    {
      std::vector<std::size_t> order(planned.size());
      for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
      std::stable_sort(
        order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
      return order;
    };
    // The best by the coarse fit are registered in full (reduced), and
    // ordered by that fit; the rest keep the coarse order after them.
    // A model the copy lies on in its own pose fits at least as its pose
    // fit says (a crop that left little of the median pairing).
    for (std::size_t i = 0; i < planned.size(); ++i)
    {
      const auto p = poseFit.find(planned[i].second);
      if (p != poseFit.end())
        coarse[i] = std::min(coarse[i], p->second);
    }
    const std::vector<std::size_t> first = byFit(coarse);
    for (std::size_t k = 0; k < first.size() && k < kRefinedRanks; ++k)
    {
      const std::size_t i = first[k];
      if (refs[i] && std::isfinite(coarse[i]))
        fit[i] = fitOf(refs[i]->reference, RankingOptions());
      const auto p = poseFit.find(planned[i].second);
      if (p != poseFit.end())
        fit[i] = std::min(fit[i], p->second);
    }
    const std::vector<std::size_t> order = byFit(fit);
    const double best = fit[order.front()];
    if (!std::isfinite(best))
    {
      planned.resize(Candidates); // nothing registered: the shape order
      return Candidates;
    }
    // The best, then those that fit within kFitRange of it and under kUnfit
    // (a model the suspect does not lie on reads nothing of its mark, at
    // the price of a full extraction); the next ones by fit after them.
    std::vector<std::pair<double, std::string>> ranked;
    std::size_t within = 0;
    for (std::size_t k = 0; k < order.size() && ranked.size() < Candidates; ++k)
    {
      const std::size_t i = order[k];
      if (within == k && (k == 0 || fit[i] <= std::min(kFitRange * best, kUnfit)))
        ++within;
      ranked.push_back(planned[i]);
      RegistrationFit[planned[i].second] = fit[i];
    }
    R.ranked = std::max(R.ranked, planned.size());
    planned = std::move(ranked);
    return within;
  }

  // The probability of accusing an innocent by accusing s's licensee, with
  // every hypothesis so far and the planned ones counted, and every soft
  // reading made (each may have read a guilty copy).
  double FalseAccusation(const LicenseeScore& s) const
  {
    double soft = 0;
    for (const auto& rd : R.readings)
      soft += static_cast<double>(rd.soft.size());
    return AccusationProbability(s, static_cast<double>(Hypotheses + Planned), soft);
  }

  // Whether the best score so far accuses.
  bool Accuses() const
  {
    const LicenseeScore* best = nullptr;
    for (const auto& s : R.scores)
      if (!best || s.p_value < best->p_value)
        best = &s;
    return best && FalseAccusation(*best) <= R.threshold;
  }

  // A copy's record file (registry paths are relative to its folder).
  std::string RecordFile(const trace_detail::Issued& copy) const
  {
    return copy.record[0] == '/' || Catalogue.root.empty() ? copy.record
                                                           : Catalogue.root + "/" + copy.record;
  }

  // The model's records checked against the registry's sha256 in
  // licensee order until one is the registered one, which reads the
  // suspect ("" if none is); those found bad on the way are reported.
  std::string AuthenticRecord(const MethodDescription& m,
    const std::string& model,
    const Holders& holders,
    std::string& recordSha)
  {
    std::string record;
    std::vector<std::string> bad;
    for (const auto& h : holders)
    {
      if (h.second.record.empty())
      {
        bad.push_back(h.first + "'s copy has no record registered");
        continue;
      }
      const std::string file = RecordFile(h.second);
      const RecordState st = CheckRecord(file, h.second.record_sha256);
      if (st == RecordState::Good)
      {
        record = file;
        recordSha = h.second.record_sha256;
        break; // one authentic record reads the suspect
      }
      bad.push_back(file + " (" + h.first + "'s) " +
                    (st == RecordState::Missing ? "is missing or unreadable"
                                                : "is not the registered record (its sha256 "
                                                  "differs)"));
    }
    // A few named, the rest counted (a model of many licensees whose
    // records are all gone would otherwise fill the report).
    constexpr std::size_t kNamed = 3;
    for (std::size_t i = 0; i < bad.size() && i < kNamed; ++i)
      R.skipped.push_back(m.name + " " + model + ": record " + bad[i]);
    if (bad.size() > kNamed)
      R.skipped.push_back(m.name + " " + model + ": " + std::to_string(bad.size() - kNamed) +
                          " more records missing, altered or not registered");
    return record;
  }

  const TraceCatalogue& Catalogue;
  TraceResult& R;
  std::size_t Candidates;                   // models a private configuration may read
  std::map<std::string, std::string> KeyOf; // fingerprint -> key
  std::shared_ptr<const TraceIndex> OwnIndex;
  const TraceIndex* Index = nullptr;
  std::map<Config, const ConfigCopies*> Configs; // those whose key was given
  vtkSmartPointer<vtkPolyData> Suspect;
  ShapeSummary SuspectShape;
  std::vector<double> Descriptor;                // the suspect's shape
  std::map<std::string, double> ModelDistance;   // of the candidates read
  std::map<std::string, double> RegistrationFit; // of the candidates ranked and read
  std::unique_ptr<TriMesh> Target;               // the suspect's triangles, once ranked
  std::unique_ptr<RegistrationTarget> Registration;
  std::size_t Hypotheses = 0;                 // of the readings made
  std::size_t Planned = 0, PlannedBefore = 0; // of the candidates planned, not read
  std::vector<std::string> Unreadable;        // candidate models with no record left
  std::map<std::tuple<std::string, std::size_t, bool>, std::shared_ptr<const std::vector<double>>>
    NeighbourCache;
};
} // namespace

TraceResult TraceSuspect(const std::string& path,
  const TraceCatalogue& catalogue,
  const std::vector<std::string>& keys,
  double false_accusation,
  std::size_t candidates)
{
  if (!(false_accusation > 0 && false_accusation < 1))
    throw std::invalid_argument("the false-accusation probability must be in (0, 1)");
  if (keys.empty())
    throw std::invalid_argument("no key to trace with");
  if (candidates == 0)
    throw std::invalid_argument("a trace reads at least one candidate model");
  TraceResult r;
  r.suspect = path;
  r.threshold = false_accusation;
  r.registry_head = catalogue.head;
  Tracer t(catalogue, keys, r, candidates);
  t.GroupCopies();
  t.ReadSuspect(path);
  t.ReadAll();
  t.Conclude(false_accusation);
  r.all_scores = r.scores;
  if (r.scores.size() > 5)
    r.scores.resize(5);
  return r;
}
} // namespace meshmark
