// SPDX-License-Identifier: GPL-3.0-or-later
// The bench's report: the cells summarised per method x mesh x operating
// point, as CSV, a Markdown report in the protocol's layout, and JSON.
#include "bench_detail.h"

#include "crypto/payload_codec.h"
#include "evaluation_error.h"
#include "formats/safe_output.h"
#include "formats/text.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iomanip>
#include <sstream>
#include <sys/stat.h>

namespace meshmark
{
using namespace bench_detail;
// A report or cell file, written atomically; a failure is an output error.
void WriteBenchFile(const std::string& path, const std::string& text)
{
  try
  {
    WriteFileAtomically(path, text);
  }
  catch (const std::runtime_error& e)
  {
    throw EvaluationError(EvaluationError::Output, e.what());
  }
}

void MakeBenchDir(const std::string& d)
{
  if (mkdir(d.c_str(), 0755) != 0 && errno != EEXIST)
    throw EvaluationError(EvaluationError::Output, d + ": cannot create the folder");
}

namespace
{
std::string Fmt(double v, int prec = 3)
{
  if (std::isnan(v))
    return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

} // namespace

std::string ClockText(double s)
{
  const int t = static_cast<int>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d:%02d:%02d", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

namespace
{
// The cells summarised, by "method|mesh|point".
std::map<std::string, Summary> Summarise(const std::vector<nlohmann::json>& cells)
{
  std::map<std::string, Summary> sum; // method|mesh|point
  for (const auto& r : cells)
  {
    Summary& s = sum[r["method"].get<std::string>() + "|" + r["mesh"].get<std::string>() + "|" +
                     r["operating_point"].get<std::string>()];
    if (r.contains("error"))
    {
      ++s.errors;
      continue;
    }
    s.strength.push_back(r["strength"].get<double>());
    s.mrms.push_back(r["mrms_percent"].get<double>());
    s.hausdorff.push_back(r["hausdorff_percent"].get<double>());
    s.msdm2.push_back(r["msdm2"].get<double>());
    for (const auto& a : r["attacks"])
      if (a.contains("ber"))
      {
        s.ber[{ a["attack"].get<std::string>(), a["level"].get<std::string>() }].push_back(
          a["ber"].get<double>());
        if (a.contains("payload_ok") && a["attack"] != "none")
        {
          const bool ok = a["payload_ok"].get<bool>();
          ++s.read;
          s.payload_ok += ok;
          s.missed_at_low_ber += !ok && a["ber"].get<double>() <= 0.05;
        }
      }
  }
  return sum;
}

// CSV: one row per method x mesh x point x attack level; and the same as JSON.
nlohmann::json SummaryTable(const std::map<std::string, Summary>& sum, std::ostringstream& csv)
{
  csv << "method,mesh,operating_point,attack,level,trials,mean_ber\n";
  nlohmann::json summary = nlohmann::json::array();
  for (const auto& kv : sum)
  {
    std::istringstream k(kv.first);
    std::string method, mesh, point;
    std::getline(k, method, '|');
    std::getline(k, mesh, '|');
    std::getline(k, point, '|');
    nlohmann::json bers = nlohmann::json::array();
    for (const auto& b : kv.second.ber)
    {
      csv << method << "," << mesh << "," << point << "," << b.first.first << "," << b.first.second
          << "," << b.second.size() << "," << Mean(b.second) << "\n";
      bers.push_back({ { "attack", b.first.first },
        { "level", b.first.second },
        { "trials", b.second.size() },
        { "mean_ber", Mean(b.second) } });
    }
    summary.push_back({ { "method", method },
      { "mesh", mesh },
      { "operating_point", point },
      { "mean_strength", Mean(kv.second.strength) },
      { "mean_mrms_percent", Mean(kv.second.mrms) },
      { "mean_hausdorff_percent", Mean(kv.second.hausdorff) },
      { "mean_msdm2", Mean(kv.second.msdm2) },
      { "failed_trials", kv.second.errors },
      { "ber", bers } });
  }
  return summary;
}

// One mesh's section of the report: the distortion reached, then BER per
// attack level with one column per method and operating point.
void MeshSection(const BenchConfig& c,
  const BenchMesh& mesh,
  const nlohmann::json& info,
  const std::map<std::string, Summary>& sum,
  const std::vector<nlohmann::json>& cells,
  const nlohmann::json& plots,
  std::ostringstream& md)
{
  md << "## " << mesh.name << " (" << info["vertices"].get<long long>() << " vertices, "
     << info["faces"].get<long long>() << " faces, "
     << (info["closed"].get<bool>() ? "closed" : "open") << ")\n\n";
  std::vector<std::pair<std::string, const Summary*>> cols;
  for (const auto& m : c.methods)
    for (const auto& p : c.points)
    {
      auto it = sum.find(m.label + "|" + mesh.name + "|" + p.name);
      if (it != sum.end())
        cols.push_back({ m.label + ", " + p.name, &it->second });
    }
  md << "| | ";
  for (const auto& col : cols)
    md << col.first << " | ";
  md << "\n|---|";
  for (std::size_t i = 0; i < cols.size(); ++i)
    md << "---|";
  md << "\n";
  auto row = [&](const std::string& label, const std::function<std::string(const Summary&)>& f)
  {
    md << "| " << label << " | ";
    for (const auto& col : cols)
      md << f(*col.second) << " | ";
    md << "\n";
  };
  row("strength (alpha)", [](const Summary& s) { return Fmt(Mean(s.strength), 4); });
  row("embedding MRMS %", [](const Summary& s) { return Fmt(Mean(s.mrms), 4); });
  row("embedding Hausdorff %", [](const Summary& s) { return Fmt(Mean(s.hausdorff), 4); });
  row("embedding MSDM2", [](const Summary& s) { return Fmt(Mean(s.msdm2), 3); });
  row("trials", [](const Summary& s) { return std::to_string(s.strength.size() + s.errors); });
  row("failed trials", [](const Summary& s) { return std::to_string(s.errors); });
  row("BER, no attack",
    [](const Summary& s)
    {
      auto b = s.ber.find({ "none", "" });
      return b == s.ber.end() ? std::string("-") : Fmt(Mean(b->second));
    });
  for (const auto& a : c.attacks)
  {
    std::string label = a.name;
    if (a.levels.size() > 1 || !a.levels[0].empty())
    {
      label += " ";
      for (std::size_t i = 0; i < a.levels.size(); ++i)
        label += (i ? " / " : "") + a.levels[i];
    }
    row(label,
      [&](const Summary& s)
      {
        std::string cell;
        for (std::size_t i = 0; i < a.levels.size(); ++i)
        {
          auto b = s.ber.find({ a.name, a.levels[i] });
          cell +=
            (i ? " / " : "") + (b == s.ber.end() ? std::string("err") : Fmt(Mean(b->second), 2));
        }
        return cell;
      });
  }
  if (c.ecc)
  {
    row("payload decoded right (ECC), attacked",
      [](const Summary& s)
      { return std::to_string(s.payload_ok) + " of " + std::to_string(s.read); });
    row("not decoded though raw BER <= 0.05",
      [](const Summary& s) { return std::to_string(s.missed_at_low_ber); });
  }
  row("mean over all attack levels",
    [&](const Summary& s)
    {
      std::vector<double> all;
      for (const auto& b : s.ber)
        if (b.first.first != "none")
          all.push_back(Mean(b.second));
      return Fmt(Mean(all), 3);
    });
  md << "\n";
  for (const auto& r : cells)
    if (r.contains("error") && r["mesh"] == mesh.name)
      md << "- failed: " << r["method"].get<std::string>() << ", "
         << r["operating_point"].get<std::string>() << ", trial " << r["trial"].get<int>() << ": "
         << r["error"].get<std::string>() << "\n";
  md << "\n";
  for (const auto& p : plots)
    if (p.get<std::string>().find("plots/" + mesh.name + "_") == 0)
      md << "![" << p.get<std::string>() << "](" << p.get<std::string>() << ")\n";
  md << "\n";
}
} // namespace

void WriteBenchReports(const BenchConfig& c,
  const std::vector<nlohmann::json>& cells,
  const std::map<std::string, nlohmann::json>& meshInfo,
  const std::string& dir,
  bool quiet,
  std::size_t cells_in_config)
{
  const bool partial = cells_in_config > cells.size();
  const std::map<std::string, Summary> sum = Summarise(cells);
  std::ostringstream csv;
  const nlohmann::json summary = SummaryTable(sum, csv);
  WriteBenchFile(dir + "/results.csv", csv.str());

  nlohmann::json plots = nlohmann::json::array();
  WritePlots(c, sum, cells, dir, quiet, plots);

  // Markdown: per mesh, the distortion reached, then BER per attack level
  // with one column per method and operating point (the protocol's layout).
  std::ostringstream md;
  md << "# MeshMark benchmark: " << c.name << "\n\n";
  if (partial)
    md << "**Partial report: " << cells.size() << " of " << cells_in_config
       << " cells done** (cells run trial by trial; the row \"trials\" gives each column's count, "
          "and every mean below is over those trials only).\n\n";
  md << "Mean over " << c.trials << " trial(s), each with its own key and "
     << (c.ecc ? std::to_string(EccPayloadBits(static_cast<std::size_t>(c.bits))) +
                   "-bit payload in " + std::to_string(c.bits) +
                   " raw bits (error correction: CRC-16 and the rate-1/2 code)"
               : std::to_string(c.bits) + "-bit payload")
     << " derived from seed " << c.seed << ". BER = fraction of raw embedded bits "
     << "wrong (before any error correction). MRMS and Hausdorff in % of the bounding-box diagonal "
     << "(Metro-style, " << c.samples << " samples per surface); MSDM2 with c = 1. "
     << "Simplification levels are the percentage of faces removed.\n\n";
  for (const auto& mesh : c.meshes)
    MeshSection(c, mesh, meshInfo.at(mesh.name), sum, cells, plots, md);
  WriteBenchFile(dir + "/report.md", md.str());

  nlohmann::json results = { { "config", c.name },
    { "config_hash", c.hash },
    { "seed", c.seed },
    { "trials", c.trials },
    { "bits", c.bits },
    { "ecc", c.ecc },
    { "meshes", meshInfo },
    { "summary", summary },
    { "plots", plots },
    { "cells", cells },
    { "cells_in_config", partial ? cells_in_config : cells.size() },
    { "partial", partial },
    { "version", MESHMARK_VERSION } };
  WriteBenchFile(dir + "/results.json", JsonText(results, 1));
}
} // namespace meshmark
