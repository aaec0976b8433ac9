// SPDX-License-Identifier: GPL-3.0-or-later
#include "bench.h"

#include "calibration.h"
#include "cli_support.h"
#include "keyed_prf.h"
#include "mesh_cleaning.h"
#include "mesh_formats.h"
#include "payload_codec.h"
#include "pipeline.h"

#include "vtkAlgorithm.h"
#include "vtkMSDM2.h"
#include "vtkMeshMarkEmbedFilter.h"
#include "vtkMeshMarkErrorObserver.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSurfaceDistance.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace meshmark
{
namespace
{
struct MethodSpec
{
  std::string label;  // as reported, e.g. "cho-mean-area"
  std::string method; // cho-mean | cho-var
  bool area_weighted = false;
  bool equal_area = false; // geodesic: equal-area strips
  // Further embedding-stage parameters (e.g. normal-bins: bins, radius,
  // mean_cost, stable_bins), as the stage's registry names them.
  std::map<std::string, std::string> params;
};

struct OperatingPoint
{
  std::string name;   // geometric | perceptual | ...
  std::string metric; // mrms | msdm2
  double target = 0;
};

struct AttackRun
{
  std::string name;                // command-line attack name
  std::vector<std::string> levels; // {""} for attacks without a level
};

struct MeshSpec
{
  std::string name, path;
};

struct Config
{
  std::string name;
  std::uint64_t seed = 1;
  int trials = 5;
  int bits = 64;
  int samples = 100000; // MRMS samples per surface
  std::vector<MeshSpec> meshes;
  std::vector<MethodSpec> methods;
  std::vector<OperatingPoint> points;
  std::vector<AttackRun> attacks;
  std::string hash; // of the canonical JSON: cells from another config are recomputed
};

[[noreturn]] void Bad(const std::string& file, const std::string& what)
{
  throw CliError(kExitUsage, file + ": " + what);
}

std::string LevelString(const nlohmann::json& v)
{
  if (v.is_string())
    return v.get<std::string>();
  if (v.is_number_integer())
    return std::to_string(v.get<long long>());
  std::ostringstream s;
  s << v.get<double>();
  return s.str();
}

std::string DirOf(const std::string& file)
{
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? "." : file.substr(0, slash);
}

Config LoadConfig(const std::string& file)
{
  std::ifstream in(file);
  if (!in)
    throw CliError(kExitInput, file + ": cannot open the bench configuration");
  nlohmann::json j;
  try
  {
    j = nlohmann::json::parse(in);
  }
  catch (const nlohmann::json::exception& e)
  {
    Bad(file, std::string("not valid JSON (") + e.what() + ")");
  }
  static const char* known[] = { "name",
    "description",
    "seed",
    "trials",
    "bits",
    "samples",
    "mesh_dir",
    "meshes",
    "methods",
    "operating_points",
    "attacks" };
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::find_if(std::begin(known),
          std::end(known),
          [&](const char* k) { return it.key() == k; }) == std::end(known))
      Bad(file, "unknown key '" + it.key() + "'");
  Config c;
  c.name = j.value("name", std::string("bench"));
  c.seed = j.value("seed", 1ull);
  c.trials = j.value("trials", 5);
  c.bits = j.value("bits", 64);
  c.samples = j.value("samples", 100000);
  if (c.trials < 1 || c.bits < 1 || c.samples < 100)
    Bad(file, "trials, bits and samples must be positive (samples >= 100)");
  // Mesh folder: "mesh_dir" (relative to the config), else MESHMARK_DATA,
  // else the project's fetched meshes.
  std::string dir;
  if (j.contains("mesh_dir"))
    dir = j["mesh_dir"].get<std::string>();
  else if (const char* env = std::getenv("MESHMARK_DATA"))
    dir = env;
  else
    dir = DirOf(file) + "/../data/cache/meshes";
  if (!dir.empty() && dir[0] != '/' && j.contains("mesh_dir"))
    dir = DirOf(file) + "/" + dir;
  if (!j.contains("meshes") || !j["meshes"].is_array() || j["meshes"].empty())
    Bad(file, "\"meshes\" must be a non-empty array of file names");
  for (const auto& m : j["meshes"])
  {
    const std::string n = m.get<std::string>();
    c.meshes.push_back({ n, n[0] == '/' ? n : dir + "/" + n });
  }
  if (!j.contains("methods") || !j["methods"].is_array() || j["methods"].empty())
    Bad(file, "\"methods\" must be a non-empty array");
  for (const auto& m : j["methods"])
  {
    MethodSpec s;
    if (m.is_string())
      s.method = s.label = m.get<std::string>();
    else
    {
      s.method = m.value("method", std::string());
      s.area_weighted = m.value("area_weighted", false);
      s.equal_area = m.value("equal_area", false);
      s.label =
        m.value("label", s.method + (s.area_weighted ? "-area" : "") + (s.equal_area ? "-ea" : ""));
      if (m.contains("params"))
      {
        if (!m["params"].is_object())
          Bad(file, "a method's \"params\" must be an object");
        for (auto it = m["params"].begin(); it != m["params"].end(); ++it)
          s.params[it.key()] = it->is_string() ? it->get<std::string>() : it->dump();
      }
    }
    if (s.method != "cho-mean" && s.method != "cho-var" && s.method != "geodesic-mean" &&
        s.method != "geodesic-var" && s.method != "normal-bins")
      Bad(file,
        "unknown method '" + s.method +
          "' (known: cho-mean, cho-var, geodesic-mean, geodesic-var, normal-bins)");
    if (s.area_weighted && s.method.rfind("geodesic-", 0) == 0)
      Bad(file, "area_weighted is a Cho and normal-bins option; " + s.method + " has none");
    if (s.equal_area && s.method.rfind("geodesic-", 0) != 0)
      Bad(file, "equal_area is a geodesic option; " + s.method + " has none");
    c.methods.push_back(s);
  }
  if (!j.contains("operating_points"))
    c.points = { { "geometric", "mrms", 0.02 }, { "perceptual", "msdm2", 0.20 } };
  else
    for (const auto& p : j["operating_points"])
    {
      OperatingPoint o{
        p.value("name", std::string()), p.value("metric", std::string()), p.value("target", 0.0)
      };
      if ((o.metric != "mrms" && o.metric != "msdm2") || !(o.target > 0) || o.name.empty())
        Bad(file, "an operating point needs a name, metric 'mrms' or 'msdm2' and a target > 0");
      c.points.push_back(o);
    }
  if (!j.contains("attacks") || !j["attacks"].is_array())
    Bad(file, "\"attacks\" must be an array");
  for (const auto& a : j["attacks"])
  {
    AttackRun r;
    r.name = a.is_string() ? a.get<std::string>() : a.value("name", std::string());
    const AttackSpec* spec = FindAttack(r.name);
    if (!spec)
      Bad(file, "unknown attack '" + r.name + "' (see meshmark attack --list)");
    if (a.is_object() && a.contains("levels"))
      for (const auto& l : a["levels"])
        r.levels.push_back(LevelString(l));
    else if (spec->levelParam)
    {
      std::istringstream ls(spec->levels); // the protocol's levels
      for (std::string l; ls >> l;)
        r.levels.push_back(l);
    }
    else
      r.levels.push_back("");
    c.attacks.push_back(r);
  }
  c.hash = BitsToHex(KeyedStream(j.dump(), "bench-config").Bits(64));
  return c;
}

struct Cell
{
  std::size_t method, mesh, point;
  int trial;
  std::string id;
};

std::string CellId(const Config& c, const Cell& x)
{
  std::string id = c.methods[x.method].label + "__" + c.meshes[x.mesh].name + "__" +
                   c.points[x.point].name + "__t" + std::to_string(x.trial);
  for (char& ch : id)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_')
      ch = '_';
  return id;
}

vtkSmartPointer<vtkPolyData> Copy(vtkDataObject* d)
{
  auto p = vtkSmartPointer<vtkPolyData>::New();
  p->DeepCopy(vtkPolyData::SafeDownCast(d));
  return p;
}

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

// One cell: derive key and payload, calibrate, then every attack level.
nlohmann::json RunCell(const Config& c, const Cell& x, vtkPolyData* original)
{
  const MethodSpec& m = c.methods[x.method];
  const OperatingPoint& op = c.points[x.point];
  auto mesh = Copy(original);
  // Key and payload from the config's seed and the cell's identity only, so
  // that a rerun, any job count and any cell order give the same numbers.
  KeyedStream ks(SeedKey(c.seed), "bench-cell:" + x.id);
  std::string key(32, '\0');
  for (auto& ch : key)
    ch = static_cast<char>(ks.NextBelow(256));
  const Bits payloadBits = ks.Bits(static_cast<std::size_t>(c.bits));
  const std::string payload = BitsToHex(payloadBits);

  std::map<std::string, std::string> ep = {
    { "key", key }, { "payload", payload }, { "bits", std::to_string(c.bits) }
  };
  // The owner's record of a private method: a temporary file of the cell.
  struct TempFile
  {
    std::string path;
    ~TempFile()
    {
      if (!path.empty())
        std::remove(path.c_str());
    }
  } record;
  const bool privateMethod = m.method == "normal-bins";
  if (privateMethod)
  {
    char tmpl[] = "/tmp/meshmark-bench-record-XXXXXX";
    const int fd = mkstemp(tmpl);
    if (fd < 0)
      throw std::runtime_error("cannot create a temporary record file");
    close(fd);
    record.path = tmpl;
    ep["record"] = record.path;
  }
  if (m.method.rfind("geodesic-", 0) == 0)
    ep["equal_area"] = m.equal_area ? "true" : "false";
  else
    ep["area_weighted"] = m.area_weighted ? "true" : "false";
  for (const auto& kv : m.params)
    ep[kv.first] = kv.second;
  vtkSmartPointer<vtkAlgorithm> embed = MakeStage(m.method + "-embed", ep);
  vtkNew<vtkMeshMarkErrorObserver> errors;
  errors->Watch(embed);
  embed->SetInputDataObject(mesh);
  auto* e = vtkMeshMarkEmbedFilter::SafeDownCast(embed);
  auto distortion = [&](double a)
  {
    e->SetStrength(a);
    e->Update();
    if (errors->HasError())
      throw std::runtime_error(errors->GetErrors().front());
    auto* out = vtkPolyData::SafeDownCast(e->GetOutputDataObject(0));
    return op.metric == "mrms" ? Mrms(mesh, out, c.samples) : Msdm2(mesh, out);
  };
  nlohmann::json r = { { "id", x.id },
    { "config_hash", c.hash },
    { "method", m.label },
    { "mesh", c.meshes[x.mesh].name },
    { "operating_point", op.name },
    { "trial", x.trial },
    { "payload", payload } };
  const auto t0 = std::chrono::steady_clock::now();
  Calibration cal;
  try
  {
    cal = CalibrateStrength(
      distortion, op.target, DefaultStrength(m.method), 1e-4, CalibrationCeiling(m.method));
  }
  catch (const std::exception& ex)
  {
    r["error"] = ex.what();
    return r;
  }
  // Unreached bits at the calibrated strength: the method is past what it
  // can carry; step down while that helps (still within the budget).
  const auto reduced = ReduceWhileUnreached(
    [&](double a)
    {
      e->SetStrength(a);
      e->Update();
      return e->GetUnreachedBits();
    },
    cal.strength);
  if (reduced.first != cal.strength)
  {
    r["calibrated_strength"] = cal.strength;
    cal.strength = reduced.first;
  }
  e->SetStrength(cal.strength);
  e->Update();
  auto marked = Copy(e->GetOutputDataObject(0));
  double hausdorff = 0;
  const double mrms = Mrms(mesh, marked, c.samples, &hausdorff);
  r["strength"] = cal.strength;
  r["calibration"] = cal.evaluations;
  r["mrms_percent"] = mrms;
  r["hausdorff_percent"] = hausdorff;
  r["msdm2"] = op.metric == "msdm2" && !r.contains("calibrated_strength") ? cal.distortion
                                                                          : Msdm2(mesh, marked);
  r["unreached_bits"] = e->GetUnreachedBits();
  r["embed_and_calibrate_seconds"] =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json attacks = nlohmann::json::array();
  auto extractBer = [&](vtkAlgorithm* source, std::string& err) -> double
  {
    std::map<std::string, std::string> xp = { { "key", key },
      { "bits", std::to_string(c.bits) },
      { "strength", std::to_string(cal.strength) } };
    if (m.method.rfind("cho-", 0) == 0)
      xp["area_weighted"] = m.area_weighted ? "true" : "false";
    else if (privateMethod)
    {
      // The benchmark measures bits: extraction never refuses a mesh.
      xp["record"] = record.path;
      xp["max_residual"] = "1";
      xp["min_inliers"] = "0";
    }
    else
      xp["equal_area"] = m.equal_area ? "true" : "false";
    vtkSmartPointer<vtkAlgorithm> x = MakeStage(m.method + "-extract", xp);
    vtkNew<vtkMeshMarkErrorObserver> xe;
    xe->Watch(x);
    if (source)
      x->SetInputConnection(source->GetOutputPort());
    else
      x->SetInputDataObject(marked);
    x->Update();
    if (xe->HasError())
    {
      err = xe->GetErrors().front();
      return -1;
    }
    const std::string got = vtkMeshMarkExtractFilter::SafeDownCast(x)->GetBitsString();
    Bits b(got.size());
    for (std::size_t i = 0; i < got.size(); ++i)
      b[i] = got[i] == '1';
    return BitErrorRate(payloadBits, b);
  };
  {
    std::string err;
    const double ber = extractBer(nullptr, err);
    attacks.push_back({ { "attack", "none" }, { "level", "" }, { "ber", ber } });
  }
  for (const auto& a : c.attacks)
  {
    const AttackSpec* spec = FindAttack(a.name);
    for (const auto& level : a.levels)
    {
      nlohmann::json row = { { "attack", a.name }, { "level", level } };
      try
      {
        const std::uint64_t seed =
          KeyedStream(SeedKey(c.seed), "bench-attack:" + x.id + ":" + a.name + ":" + level)
            .NextU64() >>
          1;
        vtkSmartPointer<vtkAlgorithm> atk =
          MakeStage(spec->stage, AttackParams(*spec, level, seed));
        vtkNew<vtkMeshMarkErrorObserver> ae;
        ae->Watch(atk);
        atk->SetInputDataObject(marked);
        atk->Update();
        std::string err;
        if (ae->HasError())
          err = ae->GetErrors().front();
        const double ber = err.empty() ? extractBer(atk, err) : -1;
        if (!err.empty())
          row["error"] = err;
        else
        {
          row["ber"] = ber;
          row["vertices"] =
            vtkPolyData::SafeDownCast(atk->GetOutputDataObject(0))->GetNumberOfPoints();
        }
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

// A report or cell file, written atomically; a failure is an output error.
void WriteReportFile(const std::string& path, const std::string& text)
{
  try
  {
    WriteFileAtomically(path, text);
  }
  catch (const std::runtime_error& e)
  {
    throw CliError(kExitOutput, e.what());
  }
}

void MakeDir(const std::string& d)
{
  if (mkdir(d.c_str(), 0755) != 0 && errno != EEXIST)
    throw CliError(kExitOutput, d + ": cannot create the folder");
}

std::string Fmt(double v, int prec = 3)
{
  if (std::isnan(v))
    return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

std::string Clock(double s)
{
  const int t = static_cast<int>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d:%02d:%02d", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

// Mean over trials, per method x mesh x operating point.
struct Summary
{
  std::vector<double> strength, mrms, hausdorff, msdm2;
  std::map<std::pair<std::string, std::string>, std::vector<double>> ber; // (attack, level)
  int errors = 0;
};

double Mean(const std::vector<double>& v)
{
  if (v.empty())
    return NAN;
  double s = 0;
  for (double x : v)
    s += x;
  return s / static_cast<double>(v.size());
}

// Distortion against strength, from every calibration step of every trial:
// one plot per mesh and operating point, one series per method.
void WriteDistortionPlots(const Config& c,
  const std::vector<nlohmann::json>& cells,
  const std::string& dir,
  nlohmann::json& plots)
{
  for (const auto& mesh : c.meshes)
    for (const auto& p : c.points)
    {
      const std::string stem = mesh.name + "_" + p.name + "_distortion";
      const std::string base = dir + "/plots/" + stem;
      std::ofstream dat(base + ".dat");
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
      dat.close();
      if (plotCmd.empty())
        continue;
      const std::string metric = p.metric == "mrms" ? "MRMS (% of bbox diagonal)" : "MSDM2";
      std::ofstream gp(base + ".gp");
      gp << "set terminal png size 800,500 font ',11'\nset output '" << base << ".png'\n"
         << "set title '" << metric << " against strength: " << mesh.name << " (" << p.name
         << " calibration)'\nset xlabel 'strength (alpha)'\nset ylabel '" << metric
         << "'\nset logscale x\nset grid\nset key outside right\n"
         << "plot " << plotCmd << ", " << p.target
         << " with lines dt 2 lc rgb 'gray' title 'budget'\n";
      gp.close();
      if (std::system(("gnuplot '" + base + ".gp' 2>/dev/null").c_str()) == 0)
        plots.push_back("plots/" + stem + ".png");
    }
}

void WritePlots(const Config& c,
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
  MakeDir(dir + "/plots");
  for (const auto& mesh : c.meshes)
    for (const auto& a : c.attacks)
    {
      const AttackSpec* spec = FindAttack(a.name);
      if (!spec->levelParam || a.levels.size() < 2)
        continue;
      bool numeric = true;
      for (const auto& l : a.levels)
        numeric = numeric && l.find_first_not_of("0123456789.-") == std::string::npos;
      const std::string base = dir + "/plots/" + mesh.name + "_" + a.name;
      std::ofstream dat(base + ".dat");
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
      dat.close();
      if (plotCmd.empty())
        continue;
      std::ofstream gp(base + ".gp");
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
      gp.close();
      if (std::system(("gnuplot '" + base + ".gp' 2>/dev/null").c_str()) == 0)
        plots.push_back("plots/" + mesh.name + "_" + a.name + ".png");
    }
  WriteDistortionPlots(c, cells, dir, plots);
}

void WriteReports(const Config& c,
  const std::vector<nlohmann::json>& cells,
  const std::map<std::string, nlohmann::json>& meshInfo,
  const std::string& dir,
  bool quiet)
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
        s.ber[{ a["attack"].get<std::string>(), a["level"].get<std::string>() }].push_back(
          a["ber"].get<double>());
  }

  // CSV: one row per method x mesh x point x attack level.
  std::ostringstream csv;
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
  WriteReportFile(dir + "/results.csv", csv.str());

  nlohmann::json plots = nlohmann::json::array();
  WritePlots(c, sum, cells, dir, quiet, plots);

  // Markdown: per mesh, the distortion reached, then BER per attack level
  // with one column per method and operating point (the protocol's layout).
  std::ostringstream md;
  md << "# MeshMark benchmark: " << c.name << "\n\n"
     << "Mean over " << c.trials << " trial(s), each with its own key and " << c.bits
     << "-bit payload derived from seed " << c.seed << ". BER = fraction of raw payload bits "
     << "wrong (no error correction). MRMS and Hausdorff in % of the bounding-box diagonal "
     << "(Metro-style, " << c.samples << " samples per surface); MSDM2 with c = 1. "
     << "Simplification levels are the percentage of faces removed.\n\n";
  for (const auto& mesh : c.meshes)
  {
    const nlohmann::json& info = meshInfo.at(mesh.name);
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
  WriteReportFile(dir + "/report.md", md.str());

  nlohmann::json results = { { "config", c.name },
    { "config_hash", c.hash },
    { "seed", c.seed },
    { "trials", c.trials },
    { "bits", c.bits },
    { "meshes", meshInfo },
    { "summary", summary },
    { "plots", plots },
    { "cells", cells },
    { "version", MESHMARK_VERSION } };
  WriteReportFile(dir + "/results.json", results.dump(1));
}
} // namespace

int RunBench(const BenchOptions& opt)
{
  const Config c = LoadConfig(opt.config);
  MakeDir(opt.out);
  MakeDir(opt.out + "/cells");

  // Meshes: read and sanitize once.
  std::map<std::string, vtkSmartPointer<vtkPolyData>> meshes;
  std::map<std::string, nlohmann::json> meshInfo;
  for (const auto& m : c.meshes)
  {
    Pipeline p(ShippedPipeline("info"), { { "input", m.path } });
    try
    {
      p.Run(false);
    }
    catch (const RunError& e)
    {
      throw CliError(kExitInput, e.what());
    }
    meshes[m.name] = Copy(p.Stage("sanitize")->GetOutputDataObject(0));
    const MeshReport& rep = vtkMeshSanitize::SafeDownCast(p.Stage("sanitize"))->GetOutputReport();
    meshInfo[m.name] = { { "file", m.path },
      { "vertices", rep.vertices },
      { "faces", rep.faces },
      { "closed", rep.closed },
      { "components", rep.components } };
  }

  std::vector<Cell> cells;
  for (std::size_t mi = 0; mi < c.methods.size(); ++mi)
    for (std::size_t me = 0; me < c.meshes.size(); ++me)
      for (std::size_t pi = 0; pi < c.points.size(); ++pi)
        for (int t = 0; t < c.trials; ++t)
        {
          Cell x{ mi, me, pi, t, "" };
          x.id = CellId(c, x);
          cells.push_back(x);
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
        r = RunCell(c, cells[i], meshes[c.meshes[cells[i].mesh].name]);
        WriteReportFile(opt.out + "/cells/" + cells[i].id + ".json", r.dump(1));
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
      d ? Clock(el / static_cast<double>(d) * static_cast<double>(todo.size() - d)) : "?";
    std::fprintf(stderr,
      "%sbench [%s] %zu/%zu cells, %s elapsed, ~%s left%s",
      tty ? "\r" : "",
      bar.c_str(),
      d,
      todo.size(),
      Clock(el).c_str(),
      eta.c_str(),
      tty ? "" : "\n");
  }
  for (auto& t : pool)
    t.join();
  if (!opt.quiet && tty)
    std::fprintf(stderr, "\n");
  if (!firstError.empty())
    throw CliError(kExitFailure, "bench: " + firstError);

  WriteReports(c, results, meshInfo, opt.out, opt.quiet);
  if (opt.json)
    PrintJson({ { "out", opt.out },
      { "cells", cells.size() },
      { "computed", todo.size() },
      { "report", opt.out + "/report.md" },
      { "results", opt.out + "/results.json" } });
  else if (!opt.quiet)
    std::cerr << "bench: wrote " << opt.out << "/report.md, results.json, results.csv\n";
  return kExitOk;
}
} // namespace meshmark
