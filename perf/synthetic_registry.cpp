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
#include "formats/mesh_formats.h"
#include "registry.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char** argv)
{
  using namespace meshmark;
  if (argc != 5)
  {
    std::cerr << "usage: synthetic_registry REGISTRY KEY_FILE MODELS LICENSEES\n";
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
    for (long m = 0; m < models; ++m)
    {
      const ModelRow& like = real[static_cast<std::size_t>(m) % real.size()];
      ModelRow model = like;
      char name[64];
      std::snprintf(name, sizeof name, "synthetic/model%07ld.ply", m);
      model.name = name;
      std::vector<double> d = nlohmann::json::parse(like.shape).get<std::vector<double>>();
      for (auto& x : d)
        x *= 0.5 + ks.NextDouble();
      model.shape = nlohmann::json(d).dump();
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
        if (!c.record.empty())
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
