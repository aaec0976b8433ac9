// SPDX-License-Identifier: GPL-3.0-or-later
// The licensee registry: one SQLite file that remembers which model went
// to which licensee with which codeword, so that a leaked copy can be
// traced. It is what an accusation rests on, so nobody without the key can
// forge, hide, roll back or misplace a record in it (docs/threat-model.md).
// Written by one process at a time (the batch's parent, or MPI rank 0),
// every copy in a transaction of its own.
//
// Tables (schema version 4; docs/batch.md, "The registry"):
//   meta(name PRIMARY KEY, value)       schema_version, key_fingerprint, created
//   models(name PRIMARY KEY, sha256, bytes, vertices, faces, diagonal,
//          area, shape, mac)            shape: the descriptor, JSON
//   licensees(name PRIMARY KEY, codeword_index UNIQUE, mac)
//   copies(model, licensee, method, options, strength, unreached_bits,
//          codeword, output, output_sha256, record, record_sha256,
//          key_fingerprint, created, mac,
//          PRIMARY KEY(model, licensee, method, options))
//   reference_readings(model, method, options, key_fingerprint, pattern,
//          complement, mac, PRIMARY KEY(model, method, options, key_fingerprint))
//   heads(seq PRIMARY KEY, rows, sum, head)
//
// Every key is a name, never a row number, so that the content does not
// depend on the order in which parallel workers finished. The key itself
// is never stored: key_fingerprint is a keyed hash that identifies it
// (KeyFingerprint); a copy's key_fingerprint names the key that issued it
// (the registry's own, or an earlier one before a rotation). Each row
// carries an HMAC under the key of every column but `created`.
//
// Tamper evidence in O(1) per commit: `sum` is the sum modulo 2^256 of a
// keyed hash of every row's MAC (a multiset hash: adding, replacing or
// removing a row changes it by one term), and each commit appends one
// head: head_n = HMAC(version, key fingerprint, n, rows, sum, head_{n-1}).
// Opening checks every row's MAC, that the rows add up to the last head's
// sum and count, and that head's MAC: a registry edited, added to or cut
// by hand, or opened with another key, is refused. The sequence number n
// and head_n (`registry head`) are the rollback evidence: an older copy of
// the file, validly signed, has an earlier head, and --expect-head refuses
// it; the chain from an expected head to the last proves descent.
//
// The schema is checked object by object at open (tables, indexes, and no
// view or trigger); triggers and views are disabled on the connection and
// the schema is not trusted (PRAGMA trusted_schema = OFF). The file is a
// plain path (never an SQLite URI), not a symbolic link, created 0600.
// Older versions (1 to 3) are refused until `meshmark registry upgrade`.
#pragma once

#include "formats/safe_output.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace meshmark
{
/// A registry that cannot be used: unreadable, another key, tampered with,
/// an old version, an unexpected schema (the command's exit 3).
class RegistryError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A registry that could not be written (disk full, I/O error): the
/// transaction was rolled back and the file is as it was (exit 4).
class RegistryWriteError : public OutputError
{
public:
  using OutputError::OutputError;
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
  std::string key_fingerprint;       // the key that issued it ("": the registry's)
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
  std::string key_fingerprint; // the key they were made with ("": the registry's)
};

/// The rows as JSON objects (field names as the columns'; shape and
/// options as their JSON text), and back: what a worker sends its parent.
/// from_json throws nlohmann::json::exception for a missing field.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ModelRow,
  name,
  sha256,
  bytes,
  vertices,
  faces,
  diagonal,
  area,
  shape)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CopyRow,
  model,
  licensee,
  method,
  options,
  strength,
  unreached_bits,
  codeword,
  output,
  output_sha256,
  record,
  record_sha256,
  key_fingerprint,
  created)
/// A reading's non-finite values are null (and read back as NaN).
void to_json(nlohmann::json& j, const ReferenceRow& r);
void from_json(const nlohmann::json& j, ReferenceRow& r);

/// A point in the registry's history: the sequence number of its last
/// commit and that commit's head digest. Text form "SEQ:HEX".
struct RegistryHead
{
  std::int64_t seq = 0;
  std::string digest;
  std::string Text() const;
  /// Parses "SEQ:HEX" (64 hex digits). Throws std::invalid_argument.
  static RegistryHead Parse(const std::string& text);
};

/// What `registry upgrade` did.
struct UpgradeReport
{
  int from_version = 0;
  std::size_t rows = 0;  // rows carried over
  bool verified = false; // every row and the digest authenticated
  std::string backup;    // the old file, kept beside the new one ("" if not kept)
  std::string text;      // what could and could not be verified, for a person
  RegistryHead head;     // the upgraded registry's
};

class Registry
{
public:
  static constexpr int kSchemaVersion = 4;

  /// Opens (create: or creates, 0600) the registry at path for the key:
  /// checks the path (a regular file or, with create, a new name; never a
  /// link or a URI), the schema, the version, the key's fingerprint, every
  /// row's MAC and the last head. Throws RegistryError (RegistryWriteError
  /// when a new file cannot be written).
  Registry(const std::string& path, const std::string& key, bool create);
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  /// The file, as given.
  const std::string& Path() const;
  /// The key's fingerprint (the registry's).
  const std::string& KeyFingerprint() const;
  /// The last commit's head.
  RegistryHead Head() const;
  /// Refuses (RegistryError) a file whose history does not hold `expected`:
  /// an older file (its last sequence number is below expected's), or one
  /// whose head at that number differs, or a chain from there to the last
  /// head that does not authenticate.
  void CheckDescendsFrom(const RegistryHead& expected) const;
  /// Things a person should know that do not stop the work: licensee names
  /// registered by an older MeshMark that collide under the name rule.
  const std::vector<std::string>& Warnings() const;

  /// Adds the licensees not yet registered, in order, each with the next
  /// codeword index (one transaction). A name equal to a registered one
  /// under the name rule (licensee_names.h) but spelled otherwise is
  /// refused (std::invalid_argument). Returns every licensee's row.
  std::vector<LicenseeRow> AddLicensees(const std::vector<std::string>& names);

  /// The model's row, if registered.
  std::optional<ModelRow> FindModel(const std::string& name) const;
  /// The copy's row, if registered.
  std::optional<CopyRow> FindCopy(const std::string& model,
    const std::string& licensee,
    const std::string& method,
    const std::string& options) const;

  /// Records a copy (and its model, if new) in one transaction, in O(1) of
  /// the rows already there. A model registered before with another sha256
  /// is refused (RegistryError); a write that fails (disk full) throws
  /// RegistryWriteError and leaves the file as it was. An empty
  /// key_fingerprint is the registry's key.
  void RecordCopy(const ModelRow& model, const CopyRow& copy);
  /// Many copies of one model in one transaction (benchmarks and tools).
  void RecordCopies(const ModelRow& model, const std::vector<CopyRow>& copies);

  /// Records the reference readings (and the model, if new) in one
  /// transaction, replacing those of the same model, method, options and key.
  void RecordReference(const ModelRow& model, const ReferenceRow& reference);
  std::optional<ReferenceRow> FindReference(const std::string& model,
    const std::string& method,
    const std::string& options,
    const std::string& key_fingerprint) const;

  std::vector<ModelRow> Models() const;
  std::vector<LicenseeRow> Licensees() const;
  std::vector<CopyRow> Copies() const;
  std::vector<ReferenceRow> References() const;

  /// The logical content: every table in key order, as JSON (timestamps
  /// included under "created"; MACs and the history left out: the same
  /// content is reached by a run resumed after a crash, in more commits).
  nlohmann::json Export() const;

  /// The key fingerprint a registry file says it was made with (not
  /// verified: to choose among several keys). Throws RegistryError.
  static std::string StoredKeyFingerprint(const std::string& path);

  /// `meshmark registry upgrade`: a registry of version 1 to 3 rewritten
  /// as version 4 (atomically; the old file kept as PATH.vN.bak). Rows of
  /// versions 2 and 3 must authenticate (row MACs and digest) under the
  /// key, else nothing is written; version 1 had no MACs, so none of its
  /// rows can be verified, and the report says so. Throws RegistryError.
  static UpgradeReport Upgrade(const std::string& path, const std::string& key);

  /// `meshmark registry rotate`: every row checked under the old key and
  /// signed again under the new one (atomically; copies keep the
  /// fingerprint of the key that issued them, and tracing needs that key
  /// to read them). The head digests change: publish the new head.
  static RegistryHead Rotate(const std::string& path,
    const std::string& old_key,
    const std::string& new_key);

  struct Impl; // opaque (the connection and the keys' MAC states)

private:
  std::unique_ptr<Impl> P;
};
} // namespace meshmark
