// SPDX-License-Identifier: GPL-3.0-or-later
// Grows a real registry into a large one for tracing experiments
// (experiments/trace-large.sh): MODELS synthetic models, each with a copy
// for each of the registry's first LICENSEES licensees (registered first
// when missing: names l0, l1, ...), in the configuration of the registry's
// first copy (method, options, codewords of the licensees), with shape
// descriptors drawn around the real models' and records that do not exist
// (a trace that reads such a candidate skips it). Rows synthetic, MAC'd
// under the registry's key like every row.
//   synthetic_registry REGISTRY KEY_FILE MODELS LICENSEES
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "decoys.h"
#include "formats/mesh_formats.h"
#include "polydata_access.h"
#include "registry.h"
#include "trial_support.h"
#include "vtkPolyData.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace
{
using namespace meshmark;
// A real model's original and its first record, for the decoys.
struct Real
{
  TriMesh mesh;
  nlohmann::json record; // without its mac
};

void WriteFile(const std::string& path, const std::string& text)
{
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  if (!f.flush())
    throw std::runtime_error("cannot write " + path);
}
} // namespace

int main(int argc, char** argv)
{
  using namespace meshmark;
  const bool records = argc == 7 && std::string(argv[5]) == "--records";
  if (argc != 5 && !records)
  {
    std::cerr << "usage: synthetic_registry REGISTRY KEY_FILE MODELS LICENSEES [--records "
                 "ORIGINALS]\n";
    return 2;
  }
  try
  {
    const std::string key = ReadFileBytes(argv[2]);
    const long models = std::stol(argv[3]);
    const long licensees = std::stol(argv[4]);
    Registry r(argv[1], key, true); // opened for writing
    const auto copies = r.Copies();
    const auto real = r.Models();
    if (copies.empty() || real.empty())
      throw std::runtime_error("the registry has no copy to take the configuration from");
    const CopyRow base = copies.front();
    std::vector<std::string> names;
    for (long l = 0; l < licensees; ++l)
      names.push_back("l" + std::to_string(l));
    const auto all = r.AddLicensees(names);
    std::map<std::string, std::int64_t> index;
    for (const auto& l : all)
      index[l.name] = l.codeword_index;
    const nlohmann::json opts = nlohmann::json::parse(base.options);
    const std::size_t bits = std::stoul(opts.value("bits", std::string("64")));
    const bool ecc = opts.value("ecc", std::string("false")) == "true";
    const std::size_t payload = ecc ? EccPayloadBits(bits) : bits;
    KeyedStream ks("seed:synthetic-registry", "descriptors");
    const std::string root = std::filesystem::path(argv[1]).parent_path().string();
    std::vector<Real> reals;
    if (records)
    {
      if (base.method != "surface-private")
        throw std::runtime_error("--records: the registry's first copy is not surface-private");
      for (const ModelRow& like : real)
      {
        Real x;
        if (!TrianglesFromPolyData(trials::Load(std::string(argv[6]) + "/" + like.name), x.mesh)
               .empty())
          throw std::runtime_error(like.name + ": not a triangle mesh");
        for (const CopyRow& c : copies)
          if (c.model == like.name && !c.record.empty())
          {
            x.record = nlohmann::json::parse(ReadFileBytes(root + "/" + c.record));
            x.record.erase("mac");
            break;
          }
        if (x.record.is_null())
          throw std::runtime_error(like.name + " has no record");
        reals.push_back(std::move(x));
      }
    }
    for (long m = 0; m < models; ++m)
    {
      const ModelRow& like = real[static_cast<std::size_t>(m) % real.size()];
      ModelRow model = like;
      char name[64];
      std::snprintf(name, sizeof name, "synthetic/model%07ld.ply", m);
      model.name = name;
      std::string recordPath, recordSha;
      if (records)
      {
        const Real& x = reals[static_cast<std::size_t>(m) % real.size()];
        const DecoyRow decoy = MakeDecoyRow(StretchedDecoy(x.mesh, ks), x.record, key);
        model.shape = decoy.shape;
        recordPath = model.name + ".record.json";
        recordSha = Sha256Hex(decoy.record);
        WriteFile(root + "/" + recordPath, decoy.record);
      }
      else
      {
        std::vector<double> d = nlohmann::json::parse(like.shape).get<std::vector<double>>();
        for (auto& x : d)
          x *= 0.5 + ks.NextDouble();
        model.shape = nlohmann::json(d).dump();
      }
      model.sha256 = Sha256Hex(model.name);
      std::vector<CopyRow> rows;
      for (const auto& n : names)
      {
        CopyRow c = base;
        c.model = model.name;
        c.licensee = n;
        c.codeword =
          BitsToHex(LicenseeCodeword(key, static_cast<std::size_t>(index.at(n)), payload));
        c.output = model.name + "/" + n + ".ply";
        c.output_sha256 = Sha256Hex(c.output);
        if (records)
        {
          c.record = recordPath;
          c.record_sha256 = recordSha;
        }
        else if (!c.record.empty())
        {
          c.record = model.name + "/" + n + ".record.json";
          c.record_sha256 = Sha256Hex(c.record);
        }
        rows.push_back(std::move(c));
      }
      r.RecordCopies(model, rows);
      if ((m + 1) % 1000 == 0)
        std::cerr << "synthetic_registry: " << (m + 1) << " of " << models << " models\n";
    }
    std::cout << r.Head().Text() << "\n";
  }
  catch (const std::exception& e)
  {
    std::cerr << "synthetic_registry: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
