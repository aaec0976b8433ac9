// SPDX-License-Identifier: GPL-3.0-or-later
// The licensee registry: one SQLite file that remembers which model went
// to which licensee with which codeword, so that a leaked copy can be
// traced. Written by one process only (the batch's parent, or MPI rank 0),
// every copy in a transaction of its own.
//
// Tables (schema version 2; README "Registry"):
//   meta(name PRIMARY KEY, value)       schema_version, key_fingerprint,
//                                       digest, created
//   models(name PRIMARY KEY, sha256, bytes, vertices, faces, diagonal,
//          area, shape, mac)            shape: the descriptor, JSON
//   licensees(name PRIMARY KEY, codeword_index UNIQUE, mac)
//   copies(model, licensee, method, options, strength, unreached_bits,
//          codeword, output, output_sha256, record, record_sha256,
//          created, mac, PRIMARY KEY(model, licensee, method, options))
//
// Every key is a name, never a row number, so that the content does not
// depend on the order in which parallel workers finished. The key itself
// is never stored: key_fingerprint is a keyed hash that identifies it
// (KeyFingerprint). Each row carries an HMAC under the key of every
// column but `created`, and meta's digest an HMAC of the row count and
// of every row's MAC in key order: a registry opened with another key, or
// edited outside MeshMark (a row changed, added or removed), is refused.
//
// Version 1 (MeshMark 0.1's first registry) had no MACs, no shape and no
// record columns; opening one with the key upgrades it in place (the key
// then vouches for its rows).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace meshmark
{
/// A registry that cannot be used: unreadable, another key, tampered with.
class RegistryError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct ModelRow
{
  std::string name; // the catalogue path relative to the job's folder
  std::string sha256;
  std::int64_t bytes = 0, vertices = 0, faces = 0;
  double diagonal = 0, area = 0;
  std::string shape; // the shape descriptor (JSON array text)
};

struct LicenseeRow
{
  std::string name;
  std::int64_t codeword_index = 0;
};

struct CopyRow
{
  std::string model, licensee, method;
  std::string options; // the method's options, JSON object text (sorted keys)
  double strength = 0;
  std::int64_t unreached_bits = 0;
  std::string codeword; // hex
  std::string output, output_sha256;
  std::string record, record_sha256; // private methods: the owner's record
  std::string created;               // UTC, ISO 8601 (not authenticated)
};

/// The owner's reference readings of a model under one method and options
/// (trace.h, ReferenceReadings): the original marked with the reference
/// pattern and with its complement, read back. Never issued.
struct ReferenceRow
{
  std::string model, method;
  std::string options; // as the copies' options
  std::vector<double> pattern, complement;
};

/// The rows as JSON objects (field names as the columns'; shape and
/// options as their JSON text), and back: what a worker sends its parent.
/// from_json throws nlohmann::json::exception for a missing field.
void to_json(nlohmann::json& j, const ModelRow& m);
void from_json(const nlohmann::json& j, ModelRow& m);
void to_json(nlohmann::json& j, const CopyRow& c);
void from_json(const nlohmann::json& j, CopyRow& c);
void to_json(nlohmann::json& j, const ReferenceRow& r);
void from_json(const nlohmann::json& j, ReferenceRow& r);

class Registry
{
public:
  static constexpr int kSchemaVersion = 3;

  /// Opens (create: or creates) the registry at path for the key. Checks
  /// the key's fingerprint and every MAC; upgrades a version-1 or -2 file.
  /// Throws RegistryError.
  Registry(const std::string& path, const std::string& key, bool create);
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  /// The file, as given.
  const std::string& Path() const;
  /// The schema version the file had when opened (1 or 2 if it was upgraded).
  int OpenedVersion() const;

  /// Adds the licensees not yet registered, in order, each with the next
  /// codeword index (one transaction). Returns every licensee's row.
  std::vector<LicenseeRow> AddLicensees(const std::vector<std::string>& names);

  /// The model's row, if registered.
  std::optional<ModelRow> FindModel(const std::string& name) const;
  /// The copy's row, if registered.
  std::optional<CopyRow> FindCopy(const std::string& model,
    const std::string& licensee,
    const std::string& method,
    const std::string& options) const;

  /// Records a copy (and its model, if new) in one transaction. A model
  /// registered before with another sha256 is refused (RegistryError).
  void RecordCopy(const ModelRow& model, const CopyRow& copy);

  /// Records the reference readings (and the model, if new) in one
  /// transaction, replacing those of the same model, method and options.
  void RecordReference(const ModelRow& model, const ReferenceRow& reference);
  std::optional<ReferenceRow> FindReference(const std::string& model,
    const std::string& method,
    const std::string& options) const;

  std::vector<ModelRow> Models() const;
  std::vector<LicenseeRow> Licensees() const;
  std::vector<CopyRow> Copies() const;
  std::vector<ReferenceRow> References() const;

  /// The logical content: every table in key order, as JSON (timestamps
  /// included under "created"; MACs left out).
  nlohmann::json Export() const;

private:
  struct Impl;
  std::unique_ptr<Impl> P;
};
} // namespace meshmark
