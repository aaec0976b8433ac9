// SPDX-License-Identifier: GPL-3.0-or-later
#include "trace.h"

#include "detection.h"
#include "method_description.h"
#include "payload_codec.h"
#include "pipeline.h"
#include "text.h"
#include "trial_support.h"
#include "vtkCellArray.h"
#include "vtkIdList.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace meshmark
{
std::string ShapeSummary::DescriptorJson() const
{
  return nlohmann::json(descriptor).dump();
}

ShapeSummary SummarizeShape(vtkPolyData* mesh)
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
  const nlohmann::json all = nlohmann::json::parse(copy_options, nullptr, false);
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
  nlohmann::json o = nlohmann::json::parse(extraction_options);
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

TraceCatalogue TraceCatalogue::From(const Registry& r)
{
  const std::string path = r.Path();
  const auto slash = path.rfind('/');
  return { r.Models(),
    r.Licensees(),
    r.Copies(),
    r.References(),
    slash == std::string::npos ? "." : path.substr(0, std::max<std::size_t>(slash, 1)) };
}

nlohmann::json TraceResult::ToJson() const
{
  using nlohmann::json;
  json scoresJson = json::array();
  for (const auto& s : scores)
    scoresJson.push_back({ { "licensee", s.licensee },
      { "model", s.model },
      { "method", s.method },
      { "options", json::parse(s.options, nullptr, false) },
      { "p_value", s.p_value },
      { "agreeing_bits", s.agreeing_bits },
      { "readings", s.readings },
      { "thresholds", s.references ? "references" : "blind" },
      { "bits", s.bits } });
  json j = { { "suspect", suspect },
    { "model", model ? json(*model) : json(nullptr) },
    { "licensee", licensee ? json(*licensee) : json(nullptr) },
    { "false_accusation", false_accusation },
    { "threshold", threshold },
    { "hypotheses", hypotheses },
    { "scores", scoresJson } };
  if (model_distance >= 0)
    j["model_distance"] = model_distance;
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

TraceResult TraceSuspect(const std::string& path,
  const TraceCatalogue& catalogue,
  const std::string& key,
  double false_accusation)
{
  if (!(false_accusation > 0 && false_accusation < 1))
    throw std::invalid_argument("the false-accusation probability must be in (0, 1)");
  TraceResult r;
  r.suspect = path;
  r.threshold = false_accusation;
  // Configurations (method, extraction options): per model, each
  // licensee's codeword and record.
  struct Issued
  {
    std::string codeword, record;
  };
  using Holders = std::map<std::string, Issued>; // by licensee
  std::map<std::pair<std::string, std::string>, std::map<std::string, Holders>> configs;
  for (const auto& c : catalogue.copies)
  {
    const MethodDescription* m = FindMethod(c.method);
    if (!m || !nlohmann::json::parse(c.options, nullptr, false).is_object())
      continue;
    configs[{ c.method, ExtractionOptions(*m, c.options) }][c.model][c.licensee] = { c.codeword,
      c.record };
  }

  // The suspect, read once; its nearest registered shapes.
  const vtkSmartPointer<vtkPolyData> suspect = trials::Load(path);
  const ShapeSummary summary = SummarizeShape(suspect);
  std::vector<std::pair<double, std::string>> nearest;
  for (const auto& model : catalogue.models)
  {
    const nlohmann::json d = nlohmann::json::parse(model.shape, nullptr, false);
    nearest.push_back(
      { d.is_array() ? ShapeDistance(summary.descriptor, d.get<std::vector<double>>())
                     : std::numeric_limits<double>::infinity(),
        model.name });
  }
  std::sort(nearest.begin(), nearest.end());
  if (!nearest.empty() && std::isfinite(nearest.front().first))
  {
    r.model_distance = nearest.front().first;
    if (nearest.front().first <= kModelTolerance)
      r.model = nearest.front().second;
  }

  std::size_t hypotheses = 0;
  auto extract = [&](const MethodDescription& m,
                   const std::string& options,
                   const std::string& record,
                   const Holders& holders,
                   const std::string& model)
  {
    bool ecc = false;
    const auto readings = ReadSoftValues(m, options, key, record, suspect, &ecc);
    std::vector<std::pair<std::string, std::string>> codewords;
    for (const auto& h : holders)
      codewords.push_back({ h.first, h.second.codeword });
    // A blind configuration's reading is standardized with the identified
    // model's reference readings under it (the first registered, if
    // several embeddings share the extraction's options).
    ReferenceReadings refs;
    if (m.blind && r.model)
      for (const auto& ref : catalogue.references)
        if (ref.model == *r.model && ref.method == m.name &&
            ExtractionOptions(m, ref.options) == options &&
            ref.pattern.size() == readings.front().size() &&
            ref.complement.size() == readings.front().size())
        {
          refs = { ref.pattern, ref.complement };
          break;
        }
    for (auto& s : ScoreLicensees(readings, codewords, ecc, refs))
    {
      s.method = m.name;
      s.options = options;
      s.model = model;
      s.references = !refs.Empty();
      hypotheses += s.readings;
      r.scores.push_back(s);
    }
  };
  for (const auto& cfg : configs)
  {
    const MethodDescription& m = GetMethod(cfg.first.first);
    if (m.blind)
    {
      // Blind: one reading, every licensee of the configuration.
      Holders all;
      for (const auto& model : cfg.second)
        for (const auto& h : model.second)
          all[h.first] = h.second;
      extract(m, cfg.first.second, "", all, "");
      continue;
    }
    // Private: read with the record of each candidate model (the nearest
    // shapes within the tolerance, at most three, or else the nearest),
    // each a hypothesis per licensee of that model.
    std::vector<std::string> candidates;
    for (const auto& n : nearest)
      if (cfg.second.count(n.second) && (n.first <= kModelTolerance || candidates.empty()) &&
          candidates.size() < 3)
        candidates.push_back(n.second);
    for (const auto& model : candidates)
    {
      const Holders& holders = cfg.second.at(model);
      const std::string record = holders.begin()->second.record;
      if (record.empty())
      {
        r.skipped.push_back(m.name + " " + model + ": no record registered");
        continue;
      }
      const std::string path =
        record[0] == '/' || catalogue.root.empty() ? record : catalogue.root + "/" + record;
      try
      {
        extract(m, cfg.first.second, path, holders, model);
      }
      catch (const std::exception& e)
      {
        // Registration against the wrong model's record may fail: that
        // candidate is out, the others stand.
        r.skipped.push_back(m.name + " with the record of " + model + ": " + e.what());
      }
    }
  }
  r.hypotheses = hypotheses;
  std::sort(r.scores.begin(),
    r.scores.end(),
    [](const LicenseeScore& a, const LicenseeScore& b)
    {
      if (a.p_value != b.p_value)
        return a.p_value < b.p_value;
      return a.licensee < b.licensee;
    });
  if (!r.scores.empty())
  {
    r.false_accusation = std::min(1.0, static_cast<double>(hypotheses) * r.scores.front().p_value);
    if (r.false_accusation <= false_accusation)
      r.licensee = r.scores.front().licensee;
  }
  if (r.scores.size() > 5)
    r.scores.resize(5);
  return r;
}
} // namespace meshmark
