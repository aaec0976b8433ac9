// SPDX-License-Identifier: GPL-3.0-or-later
// What tracing looks up for every suspect, built once per registry: the
// issued copies grouped by configuration and model, and the registered
// shapes in a k-d tree, so that a suspect is matched to its nearest models
// without a scan of the catalogue.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace meshmark
{
struct TraceCatalogue;

/// The registered shapes' descriptors, nearest first by ShapeDistance (the
/// largest relative difference). A k-d tree over u = log(max(|x|, 1e-3)):
/// for any two descriptors ShapeDistance >= 1 - exp(-max_i |u_a - u_b|),
/// so a box's distance in u bounds its shapes' distances from below, and
/// the search evaluates ShapeDistance itself only in the boxes it opens.
class ShapeIndex
{
public:
  ShapeIndex() = default;
  /// (name, descriptor) pairs; descriptors of another length than the
  /// most common one, or with non-finite values, are kept aside (compared
  /// one by one).
  explicit ShapeIndex(std::vector<std::pair<std::string, std::vector<double>>> shapes);
  /// The k nearest shapes to `descriptor`, (distance, name), nearest first
  /// (ties by name); fewer when fewer are registered.
  std::vector<std::pair<double, std::string>> Nearest(const std::vector<double>& descriptor,
    std::size_t k) const;
  std::size_t Size() const { return Names.size(); }

private:
  struct Node
  {
    std::size_t begin = 0, end = 0;  // Order[begin, end)
    std::size_t left = 0, right = 0; // children (0: a leaf)
    std::vector<double> lo, hi;      // the box in u
  };
  std::size_t Build(std::size_t begin, std::size_t end);
  std::vector<std::string> Names;
  std::vector<std::vector<double>> Descriptors, U;
  std::vector<std::size_t> Order; // indexed shapes, by node
  std::vector<std::size_t> Aside; // not indexed
  std::vector<Node> Nodes;
  std::size_t Dim = 0;
};

namespace trace_detail
{
/// A licensee's copy of a model: its codeword and the owner's record.
struct Issued
{
  std::string codeword, record, record_sha256;
};
using Holders = std::map<std::string, Issued>; // by licensee
/// A configuration: method, extraction options, issuing key's fingerprint.
using Config = std::tuple<std::string, std::string, std::string>;

/// A model's pose as registered (ShapeSummary's box and samples).
struct Pose
{
  std::vector<double> box, samples;
  std::string model;
};

struct ConfigCopies
{
  std::map<std::string, Holders> models; // by model
  Holders all;                           // every licensee's (a blind reading scores them all)
  ShapeIndex shapes;                     // the models of this configuration
  ShapeIndex shares;                     // by their descriptors' moment shares alone
  std::map<std::string, std::vector<double>> descriptors; // by model
  std::vector<Pose> poses; // of its models registered with one, by name
  std::size_t copies = 0;
};
} // namespace trace_detail

struct TraceIndex
{
  std::map<trace_detail::Config, trace_detail::ConfigCopies> configs;
  ShapeIndex shapes;         // every registered model
  std::size_t licensees = 0; // codeword indices numbered (the largest + 1)
  static std::shared_ptr<const TraceIndex> Build(const TraceCatalogue& catalogue);
};
} // namespace meshmark
