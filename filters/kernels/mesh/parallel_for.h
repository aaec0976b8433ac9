// SPDX-License-Identifier: GPL-3.0-or-later
// How a kernel runs independent work in parallel without knowing the
// threading library: the caller passes a ParallelFor (the filters pass the
// vtkSMPTools one, smp_parallel.h); results must not depend on it.
#pragma once

#include <cstddef>
#include <functional>

namespace meshmark
{
/// Runs body(begin, end) over sub-ranges covering [begin, end), possibly in
/// parallel: body must be safe to run concurrently on disjoint ranges.
using ParallelFor = std::function<
  void(std::size_t, std::size_t, const std::function<void(std::size_t, std::size_t)>&)>;

/// The sequential ParallelFor: body(begin, end) once.
void SequentialFor(std::size_t begin,
  std::size_t end,
  const std::function<void(std::size_t, std::size_t)>& body);

/// Runs a and b, side by side when parallel is set (else one after the
/// other); an exception of either is rethrown here.
void RunBoth(const ParallelFor& parallel,
  const std::function<void()>& a,
  const std::function<void()>& b);
} // namespace meshmark
