// SPDX-License-Identifier: GPL-3.0-or-later
// What the catalogue commands (batch, trace, registry) share: their
// options, and the registry opened for a command.
#pragma once

#include "registry.h"
#include "trace.h"

#include <memory>
#include <string>
#include <vector>

namespace CLI
{
class App;
}

namespace meshmark
{
struct CatalogueOptions
{
  CLI::App* list = nullptr;
  CLI::App* show = nullptr;
  CLI::App* exportCmd = nullptr;
  CLI::App* head = nullptr;
  CLI::App* upgrade = nullptr;
  CLI::App* rotate = nullptr;

  std::string job;
  int jobs = 0;
  bool json = false, quiet = false;
  std::string input, registryFile, keyFile, key;
  std::vector<std::string> keyFiles; // trace: the registry's key and older ones
  std::string newKeyFile;            // registry rotate
  std::string expectHead;            // batch, trace: --expect-head SEQ:DIGEST
  std::string evidence;              // trace --evidence DIR
  std::string falseAccusation;
  std::size_t candidates = kTraceCandidates; // trace: models read per private configuration
  std::string name, out;
};

/// The registry for a command: RegistryError as exit 3, its warnings on stderr.
std::unique_ptr<Registry> OpenRegistry(const std::string& file, const std::string& key);
/// --expect-head's text, checked before any work ("" when not given).
std::string ExpectedHead(const std::string& text);
} // namespace meshmark
