// SPDX-License-Identifier: GPL-3.0-or-later
#include "trace_index.h"

#include "description/method_description.h"
#include "formats/text.h"
#include "trace.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace meshmark
{
namespace
{
double LogScale(double x)
{
  return std::log(std::max(std::abs(x), 1e-3));
}

bool Finite(const std::vector<double>& d)
{
  return std::all_of(d.begin(), d.end(), [](double x) { return std::isfinite(x); });
}

constexpr std::size_t kLeaf = 8;
} // namespace

ShapeIndex::ShapeIndex(std::vector<std::pair<std::string, std::vector<double>>> shapes)
{
  std::sort(shapes.begin(), shapes.end());
  std::map<std::size_t, std::size_t> lengths;
  for (const auto& s : shapes)
    if (!s.second.empty() && Finite(s.second))
      lengths[s.second.size()]++;
  for (const auto& [len, count] : lengths)
    if (Dim == 0 || count > lengths[Dim])
      Dim = len;
  for (auto& s : shapes)
  {
    const std::size_t i = Names.size();
    Names.push_back(std::move(s.first));
    Descriptors.push_back(std::move(s.second));
    std::vector<double> u;
    if (Descriptors[i].size() == Dim && Finite(Descriptors[i]))
    {
      for (double x : Descriptors[i])
        u.push_back(LogScale(x));
      Order.push_back(i);
    }
    else
      Aside.push_back(i);
    U.push_back(std::move(u));
  }
  if (!Order.empty())
  {
    Nodes.emplace_back(); // node 0 is never a child: the root
    Build(0, Order.size());
  }
}

std::size_t ShapeIndex::Build(std::size_t begin, std::size_t end)
{
  const std::size_t id = Nodes.size() - 1;
  Node n;
  n.begin = begin;
  n.end = end;
  n.lo.assign(Dim, std::numeric_limits<double>::infinity());
  n.hi.assign(Dim, -std::numeric_limits<double>::infinity());
  for (std::size_t k = begin; k < end; ++k)
    for (std::size_t d = 0; d < Dim; ++d)
    {
      n.lo[d] = std::min(n.lo[d], U[Order[k]][d]);
      n.hi[d] = std::max(n.hi[d], U[Order[k]][d]);
    }
  if (end - begin > kLeaf)
  {
    std::size_t axis = 0;
    for (std::size_t d = 1; d < Dim; ++d)
      if (n.hi[d] - n.lo[d] > n.hi[axis] - n.lo[axis])
        axis = d;
    const std::size_t mid = begin + (end - begin) / 2;
    std::nth_element(Order.begin() + static_cast<std::ptrdiff_t>(begin),
      Order.begin() + static_cast<std::ptrdiff_t>(mid),
      Order.begin() + static_cast<std::ptrdiff_t>(end),
      [&](std::size_t a, std::size_t b)
      { return U[a][axis] != U[b][axis] ? U[a][axis] < U[b][axis] : a < b; });
    Nodes[id] = n;
    Nodes.emplace_back();
    const std::size_t left = Build(begin, mid);
    Nodes.emplace_back();
    const std::size_t right = Build(mid, end);
    Nodes[id].left = left;
    Nodes[id].right = right;
    return id;
  }
  Nodes[id] = n;
  return id;
}

std::vector<std::pair<double, std::string>> ShapeIndex::Nearest(
  const std::vector<double>& descriptor,
  std::size_t k) const
{
  using Hit = std::pair<double, std::string>;
  std::priority_queue<Hit> best; // the k nearest so far, worst on top
  auto consider = [&](std::size_t i)
  {
    Hit h{ ShapeDistance(descriptor, Descriptors[i]), Names[i] };
    if (best.size() < k)
      best.push(std::move(h));
    else if (h < best.top())
    {
      best.pop();
      best.push(std::move(h));
    }
  };
  if (k == 0)
    return {};
  for (std::size_t i : Aside)
    consider(i);
  if (!Nodes.empty() && descriptor.size() == Dim && Finite(descriptor))
  {
    std::vector<double> q;
    for (double x : descriptor)
      q.push_back(LogScale(x));
    auto bound = [&](const Node& n)
    {
      double gap = 0;
      for (std::size_t d = 0; d < Dim; ++d)
        gap = std::max({ gap, n.lo[d] - q[d], q[d] - n.hi[d] });
      return 1 - std::exp(-gap);
    };
    using Open = std::pair<double, std::size_t>; // (lower bound, node)
    std::priority_queue<Open, std::vector<Open>, std::greater<Open>> open;
    open.push({ bound(Nodes[0]), 0 });
    while (!open.empty())
    {
      const auto [lb, id] = open.top();
      open.pop();
      if (best.size() == k && lb > best.top().first)
        break;
      const Node& n = Nodes[id];
      if (n.left == 0)
      {
        for (std::size_t j = n.begin; j < n.end; ++j)
          consider(Order[j]);
        continue;
      }
      open.push({ bound(Nodes[n.left]), n.left });
      open.push({ bound(Nodes[n.right]), n.right });
    }
  }
  else
    for (std::size_t i : Order) // another length: every distance is infinite
      consider(i);
  std::vector<Hit> out;
  for (; !best.empty(); best.pop())
    out.push_back(best.top());
  std::reverse(out.begin(), out.end());
  return out;
}

std::shared_ptr<const TraceIndex> TraceIndex::Build(const TraceCatalogue& c)
{
  auto index = std::make_shared<TraceIndex>();
  for (const auto& l : c.licensees)
    if (l.codeword_index >= 0)
      index->licensees = std::max(index->licensees, static_cast<std::size_t>(l.codeword_index) + 1);
  std::map<std::string, std::vector<double>> descriptors;
  std::map<std::string, trace_detail::Pose> poses;
  std::vector<std::pair<std::string, std::vector<double>>> all;
  for (const auto& model : c.models)
  {
    const ShapeSummary shape = ShapeSummary::FromJson(model.shape);
    const std::vector<double>& v = shape.descriptor;
    descriptors[model.name] = v;
    if (!shape.box.empty() && !shape.samples.empty())
      poses[model.name] = { shape.box, shape.samples, model.name };
    all.push_back({ model.name, v });
  }
  index->shapes = ShapeIndex(std::move(all));
  for (const auto& copy : c.copies)
  {
    const MethodDescription* m = FindMethod(copy.method);
    if (!m || !ParseJsonBounded(copy.options).is_object())
      continue;
    const std::string fp = copy.key_fingerprint.empty() ? c.key_fingerprint : copy.key_fingerprint;
    auto& config = index->configs[{ copy.method, ExtractionOptions(*m, copy.options), fp }];
    config.models[copy.model][copy.licensee] = { copy.codeword, copy.record, copy.record_sha256 };
    config.copies++;
  }
  for (auto& [key, config] : index->configs)
  {
    std::vector<std::pair<std::string, std::vector<double>>> shapes, shares;
    for (const auto& [model, holders] : config.models)
    {
      for (const auto& h : holders)
        config.all[h.first] = h.second;
      auto d = descriptors.find(model);
      shapes.push_back({ model, d != descriptors.end() ? d->second : std::vector<double>{} });
      shares.push_back({ model, MomentShares(shapes.back().second) });
      config.descriptors[model] = shapes.back().second;
      auto p = poses.find(model);
      if (p != poses.end())
      {
        config.poses.push_back(p->second);
      }
    }
    config.shapes = ShapeIndex(std::move(shapes));
    config.shares = ShapeIndex(std::move(shares));
  }
  return index;
}
} // namespace meshmark
