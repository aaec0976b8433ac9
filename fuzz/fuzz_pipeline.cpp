// SPDX-License-Identifier: GPL-3.0-or-later
// A pipeline description (meshmark run FILE.json): parsed and built, with
// every stage made and every parameter checked, as the command does; not
// run (running reads and writes files). Built by scripts/asan.sh, which
// compiles the whole project with clang under ASan and UBSan.
#include "pipeline.h"

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char*>(data), size);
  nlohmann::json j;
  try
  {
    j = nlohmann::json::parse(text);
  }
  catch (const nlohmann::json::exception&)
  {
    return 0;
  }
  try
  {
    meshmark::Pipeline p(j, { { "input", "in.off" }, { "output", "out.vtp" }, { "key", "k" } });
  }
  catch (const meshmark::PipelineError&)
  {
  }
  catch (const meshmark::RunError&)
  {
  }
  return 0;
}
