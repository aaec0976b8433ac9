// SPDX-License-Identifier: GPL-3.0-or-later
// The bench's plots: BER against an attack's level, distortion against
// strength (gnuplot scripts and data, and the PNGs when gnuplot is there).
#include "bench_detail.h"

#include "attack_protocol.h"
#include "formats/file_policy.h"
#include "formats/safe_output.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace meshmark::bench_detail
{
double Mean(const std::vector<double>& v)
{
  if (v.empty())
    return NAN;
  double s = 0;
  for (double x : v)
    s += x;
  return s / static_cast<double>(v.size());
}

namespace
{
// A mesh's name as part of a plot's file name: a name with folders
// ("unseen/bear.off") or quotes (which gnuplot's commands hold) made flat.
std::string PlotName(std::string name)
{
  for (char& c : name)
    if (c == '/' || c == '\\' || c == '\'' || c == '"' || c == ' ')
      c = '_';
  return name;
}
} // namespace

namespace
{
// Distortion against strength, from every calibration step of every trial:
// one plot per mesh and operating point, one series per method.
void WriteDistortionPlots(const BenchConfig& c,
  const std::vector<nlohmann::json>& cells,
  const std::string& dir,
  nlohmann::json& plots)
{
  for (const auto& mesh : c.meshes)
    for (const auto& p : c.points)
    {
      const std::string stem = PlotName(mesh.name) + "_" + p.name + "_distortion";
      const std::string base = dir + "/plots/" + stem;
      std::ostringstream dat;
      std::string plotCmd;
      int index = 0;
      for (const auto& m : c.methods)
      {
        dat << "# " << m.label << "\n";
        std::vector<std::pair<double, double>> pts;
        for (const auto& r : cells)
          if (r.is_object() && r.contains("calibration") && r["mesh"] == mesh.name &&
              r["operating_point"] == p.name && r["method"] == m.label)
            for (const auto& e : r["calibration"])
              pts.emplace_back(e[0].get<double>(), e[1].get<double>());
        std::sort(pts.begin(), pts.end());
        for (const auto& q : pts)
          dat << q.first << " " << q.second << "\n";
        dat << "\n\n";
        if (!pts.empty())
          plotCmd += std::string(plotCmd.empty() ? "" : ", ") + "'" + base + ".dat' index " +
                     std::to_string(index) + " with points pt 7 title '" + m.label + "'";
        ++index;
      }
      WriteFileAtomically(base + ".dat", dat.str());
      if (plotCmd.empty())
        continue;
      const std::string metric = p.metric == "mrms" ? "MRMS (% of bbox diagonal)" : "MSDM2";
      std::ostringstream gp;
      gp << "set terminal png size 800,500 font ',11'\nset output '" << base << ".png'\n"
         << "set title '" << metric << " against strength: " << mesh.name << " (" << p.name
         << " calibration)'\nset xlabel 'strength (alpha)'\nset ylabel '" << metric
         << "'\nset logscale x\nset grid\nset key outside right\n"
         << "plot " << plotCmd << ", " << p.target
         << " with lines dt 2 lc rgb 'gray' title 'budget'\n";
      WriteFileAtomically(base + ".gp", gp.str());
      CheckOutputFile(base + ".png", "a plot"); // gnuplot writes it
      if (std::system(("gnuplot '" + base + ".gp' 2>/dev/null").c_str()) == 0)
        plots.push_back("plots/" + stem + ".png");
    }
}

// BER against the levels of one attack on one mesh: one series per method
// and operating point.
void WriteBerPlot(const BenchConfig& c,
  const std::map<std::string, Summary>& sum,
  const BenchMesh& mesh,
  const AttackRun& a,
  const std::string& dir,
  nlohmann::json& plots)
{
  const AttackSpec* spec = FindAttack(a.name);
  if (!spec || !spec->levelParam || a.levels.size() < 2)
    return; // chains: in the tables only
  bool numeric = true;
  for (const auto& l : a.levels)
    numeric = numeric && l.find_first_not_of("0123456789.-") == std::string::npos;
  const std::string base = dir + "/plots/" + PlotName(mesh.name) + "_" + a.name;
  std::ostringstream dat;
  std::string plotCmd;
  int col = 0;
  for (const auto& m : c.methods)
    for (const auto& p : c.points)
    {
      const std::string k = m.label + "|" + mesh.name + "|" + p.name;
      auto it = sum.find(k);
      if (it == sum.end())
        continue;
      dat << "# " << m.label << " " << p.name << "\n";
      for (std::size_t i = 0; i < a.levels.size(); ++i)
      {
        auto b = it->second.ber.find({ a.name, a.levels[i] });
        dat << (numeric ? a.levels[i] : std::to_string(i)) << " "
            << (b == it->second.ber.end() ? NAN : Mean(b->second)) << "\n";
      }
      dat << "\n\n";
      plotCmd += std::string(plotCmd.empty() ? "" : ", ") + "'" + base + ".dat' index " +
                 std::to_string(col++) + " with linespoints lw 2 title '" + m.label + " (" +
                 p.name + ")'";
    }
  WriteFileAtomically(base + ".dat", dat.str());
  if (plotCmd.empty())
    return;
  std::ostringstream gp;
  gp << "set terminal png size 800,500 font ',11'\nset output '" << base << ".png'\n"
     << "set title 'BER against " << a.name << " level: " << mesh.name << "'\n"
     << "set xlabel '" << spec->unit << "'\nset ylabel 'BER (mean over " << c.trials
     << " trial(s))'\nset yrange [0:0.6]\nset grid\nset key outside right\n";
  if (!numeric)
  {
    gp << "set xtics (";
    for (std::size_t i = 0; i < a.levels.size(); ++i)
      gp << (i ? ", " : "") << "'" << a.levels[i] << "' " << i;
    gp << ")\n";
  }
  gp << "plot " << plotCmd << "\n";
  WriteFileAtomically(base + ".gp", gp.str());
  CheckOutputFile(base + ".png", "a plot"); // gnuplot writes it
  if (std::system(("gnuplot '" + base + ".gp' 2>/dev/null").c_str()) == 0)
    plots.push_back("plots/" + PlotName(mesh.name) + "_" + a.name + ".png");
}
} // namespace

void WritePlots(const BenchConfig& c,
  const std::map<std::string, Summary>& sum,
  const std::vector<nlohmann::json>& cells,
  const std::string& dir,
  bool quiet,
  nlohmann::json& plots)
{
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
  {
    if (!quiet)
      std::cerr << "bench: gnuplot not found: no plots (apt-get install gnuplot-nox)\n";
    return;
  }
  MakeBenchDir(dir + "/plots");
  for (const auto& mesh : c.meshes)
    for (const auto& a : c.attacks)
      WriteBerPlot(c, sum, mesh, a, dir, plots);
  WriteDistortionPlots(c, cells, dir, plots);
}
} // namespace meshmark::bench_detail
