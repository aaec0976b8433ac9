// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmark render`: pictures of marks, rendered offscreen to PNG.
#pragma once

#include <string>

namespace meshmark
{
struct RenderOptions
{
  std::string input;        // a mesh (with its arrays), or "" with extract_json
  std::string reference;    // colour by the displacement from this original
  std::string array;        // colour by this point or cell array
  std::string extract_json; // a bar chart of the soft values of `extract --json`
  std::string output;       // the PNG
  std::string title;        // "" : one made from what is shown
  int width = 1024, height = 768;
  bool quiet = false;
};

/// Writes the picture atomically; returns an exit code, throws CliError.
int RenderPicture(const RenderOptions& options);
} // namespace meshmark
