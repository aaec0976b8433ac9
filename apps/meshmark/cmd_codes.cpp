// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark codes: what the licensee code gives at each payload size and
// licensee count: the distance between the issued codewords (measured),
// the matching bits a trace needs at a false-accusation probability with
// every hypothesis counted, and the bit error rate that leaves.
#include "cmd_support.h"
#include "command.h"
#include "crypto/detection.h"
#include "crypto/licensee_codes.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace meshmark::cli
{
namespace
{
struct CodesOptions
{
  std::vector<std::size_t> bits = { 32, 64, 100, 128, 256, 1024 };
  std::vector<std::size_t> licensees = { 64, 1000, 65536 };
  std::size_t candidates = 1;
  double false_accusation = 1e-6;
  bool json = false;
};

// The smallest number of agreeing bits k out of n whose bound (the trace's
// rule) is at most fa (n + 1 when none is).
std::size_t BitsNeeded(std::size_t n, std::size_t licensees, double hypotheses, double fa)
{
  std::vector<double> counts;
  const bool near = BeyondReedMuller(licensees, n);
  if (near)
    counts = DistanceCounts(licensees, n);
  // The bound falls as k grows: the smallest k under fa by bisection.
  auto under = [&](std::size_t k)
  { return HardAccusationBound(near ? &counts : nullptr, n, k, hypotheses, 1.0) <= fa; };
  if (!under(n))
    return n + 1;
  std::size_t lo = 0, hi = n; // under(hi)
  while (lo < hi)
  {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (under(mid))
      hi = mid;
    else
      lo = mid + 1;
  }
  return hi;
}

int CmdCodes(const CodesOptions& o)
{
  if (!(o.false_accusation > 0 && o.false_accusation < 1))
    throw CliError(kExitUsage, "--false-accusation must be in (0, 1)");
  nlohmann::json rows = nlohmann::json::array();
  if (!o.json)
    std::printf("code %s; false-accusation probability %g, %zu candidate model(s) per "
                "suspect\n%6s %10s %10s %9s %10s %12s %11s\n",
      kLicenseeCodeName,
      o.false_accusation,
      o.candidates,
      "bits",
      "licensees",
      "max",
      "distance",
      "guarantee",
      "bits needed",
      "BER allowed");
  for (const std::size_t n : o.bits)
  {
    if (n == 0 || n > 4096)
      throw CliError(kExitUsage, "--bits: " + std::to_string(n) + " is out of range [1, 4096]");
    const std::size_t max = MaxLicensees(n);
    for (const std::size_t l : o.licensees)
    {
      if (l == 0 || l > (std::size_t{ 1 } << 40))
        throw CliError(
          kExitUsage, "--licensees: " + std::to_string(l) + " is out of range [1, 2^40]");
      nlohmann::json row = { { "bits", n }, { "licensees", l }, { "max_licensees", max } };
      if (l > max)
      {
        row["served"] = false;
        rows.push_back(row);
        if (!o.json)
          std::printf("%6zu %10zu %10zu   (more licensees than %zu bits serve)\n", n, l, max, n);
        continue;
      }
      const std::size_t d = MinimumDistance("", l, n), g = GuaranteedDistance(l, n);
      const double hypotheses = static_cast<double>(l) * static_cast<double>(o.candidates);
      const std::size_t k = BitsNeeded(n, l, hypotheses, o.false_accusation);
      row["served"] = true;
      row["min_distance"] = d;
      row["guaranteed_distance"] = g;
      row["hypotheses"] = hypotheses;
      row["bits_needed"] = k <= n ? nlohmann::json(k) : nlohmann::json(nullptr);
      row["ber_allowed"] = k <= n
                             ? nlohmann::json(static_cast<double>(n - k) / static_cast<double>(n))
                             : nlohmann::json(nullptr);
      rows.push_back(row);
      if (!o.json)
      {
        if (k <= n)
          std::printf("%6zu %10zu %10zu %9zu %10zu %12zu %11.3f\n",
            n,
            l,
            max,
            d,
            g,
            k,
            static_cast<double>(n - k) / static_cast<double>(n));
        else
          std::printf("%6zu %10zu %10zu %9zu %10zu   (no reading of %zu bits reaches the bound)\n",
            n,
            l,
            max,
            d,
            g,
            n);
      }
    }
  }
  if (o.json)
    PrintJson({ { "code", kLicenseeCodeName },
      { "false_accusation", o.false_accusation },
      { "candidates", o.candidates },
      { "rows", rows } });
  return kExitOk;
}

class CodesCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("codes",
      "the licensee code at each payload size and licensee count: the codewords' minimum "
      "distance (measured), the agreeing bits a trace needs and the bit error rate it allows");
    Sub->add_option("--bits", O.bits, "payload bits N (several allowed)")->expected(1, -1);
    Sub->add_option("--licensees", O.licensees, "licensees L (several allowed)")->expected(1, -1);
    Sub
      ->add_option("--candidates",
        O.candidates,
        "models whose records a trace reads for one suspect (the hypotheses are L x this)")
      ->check(CLI::Range(std::size_t{ 1 }, std::size_t{ 1000000 }));
    Sub->add_option(
      "--false-accusation", O.false_accusation, "false-accusation probability (default 1e-6)");
    Sub->add_flag("--json", O.json, "print one JSON object on stdout");
  }
  int Run() override { return CmdCodes(O); }

private:
  CodesOptions O;
};
} // namespace

std::unique_ptr<Command> MakeCodesCommand()
{
  return std::make_unique<CodesCommand>();
}
} // namespace meshmark::cli
