// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmark registry upgrade` (a registry of versions 1 to 3 rewritten as
// version 4, after checking what can be checked) and `registry rotate`.
#include "registry_store.h"

#include "formats/file_policy.h"
#include "formats/safe_output.h"
#include "formats/text.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <unistd.h>

namespace meshmark
{
// ------------------------------------------------------- upgrade, rotation

namespace
{
// The rows of an older registry (version 1 to 3), read without trusting
// its schema beyond the plain tables.
struct OldRows
{
  std::vector<std::pair<ModelRow, std::string>> models;
  std::vector<std::pair<LicenseeRow, std::string>> licensees;
  std::vector<std::pair<CopyRow, std::string>> copies;
  std::vector<std::pair<ReferenceRow, std::string>> references;
};

bool HasColumn(sqlite3* db, const std::string& table, const std::string& column)
{
  Statement s(db, "SELECT name FROM pragma_table_info(?)", "registry");
  s.Bind(1, table);
  while (s.Step())
    if (s.Text(0) == column)
      return true;
  return false;
}

bool HasTable(const std::vector<SchemaObject>& objects, const std::string& table)
{
  for (const auto& o : objects)
    if (o[0] == "table" && o[1] == table)
      return true;
  return false;
}

OldRows ReadOldRows(sqlite3* db, bool macs, bool references, const std::string& ctx)
{
  OldRows out;
  auto col = [&](const std::string& table, const std::string& c, const std::string& fallback)
  { return HasColumn(db, table, c) ? c : fallback; };
  {
    Statement s(db,
      "SELECT name, sha256, bytes, vertices, faces, " + col("models", "diagonal", "0") + ", " +
        col("models", "area", "0") + ", " + col("models", "shape", "'[]'") + ", " +
        col("models", "mac", "''") + " FROM models ORDER BY name",
      ctx);
    while (s.Step())
      out.models.push_back(
        { ModelRow{
            s.Text(0), s.Text(1), s.Int(2), s.Int(3), s.Int(4), s.Real(5), s.Real(6), s.Text(7) },
          s.Text(8) });
  }
  {
    Statement s(db,
      "SELECT name, codeword_index, " + col("licensees", "mac", "''") +
        " FROM licensees ORDER BY name",
      ctx);
    while (s.Step())
      out.licensees.push_back({ LicenseeRow{ s.Text(0), s.Int(1) }, s.Text(2) });
  }
  {
    Statement s(db,
      "SELECT model, licensee, method, options, strength, " + col("copies", "unreached_bits", "0") +
        ", codeword, output, output_sha256, " + col("copies", "record", "''") + ", " +
        col("copies", "record_sha256", "''") + ", created, " + col("copies", "mac", "''") +
        " FROM copies ORDER BY model, licensee, method, options",
      ctx);
    while (s.Step())
    {
      CopyRow c;
      c.model = s.Text(0);
      c.licensee = s.Text(1);
      c.method = s.Text(2);
      c.options = s.Text(3);
      c.strength = s.Real(4);
      c.unreached_bits = s.Int(5);
      c.codeword = s.Text(6);
      c.output = s.Text(7);
      c.output_sha256 = s.Text(8);
      c.record = s.Text(9);
      c.record_sha256 = s.Text(10);
      c.created = s.Text(11);
      out.copies.push_back({ c, s.Text(12) });
    }
  }
  if (references)
  {
    Statement s(db,
      "SELECT model, method, options, pattern, complement, mac FROM reference_readings ORDER BY "
      "model, method, options",
      ctx);
    while (s.Step())
    {
      ReferenceRow r;
      r.model = s.Text(0);
      r.method = s.Text(1);
      r.options = s.Text(2);
      r.pattern = ParseReading(s.Text(3));
      r.complement = ParseReading(s.Text(4));
      out.references.push_back({ r, s.Text(5) });
    }
  }
  (void)macs;
  return out;
}

// A new version-4 registry at a temporary name beside path, filled by
// fill(impl, rows, sum) in one transaction, then renamed over path (the
// old file kept as backup, if given). Returns the new head.
RegistryHead Rewrite(const std::string& path,
  const std::string& key,
  const std::string& backup,
  const std::function<void(Registry::Impl&, std::int64_t&, SetSum&)>& fill,
  const std::function<void(Registry::Impl&)>& history = {})
{
  const std::string tmp = TempFileName(RealLocation(path));
  RegistryHead head;
  try
  {
    Registry::Impl impl;
    impl.SetKey(key);
    impl.OpenDatabase(tmp, true);
    impl.CreateSchema();
    if (history)
      impl.InTransaction([&] { history(impl); });
    impl.Commit([&](std::int64_t& rows, SetSum& sum) { fill(impl, rows, sum); });
    head = impl.head;
  }
  catch (...)
  {
    ::unlink(tmp.c_str());
    ::unlink((tmp + "-journal").c_str());
    throw;
  }
  if (!backup.empty() && ::link(path.c_str(), backup.c_str()) != 0 && errno != EEXIST)
  {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw RegistryWriteError("registry " + path + ": cannot keep the old file as " + backup + " (" +
                             std::strerror(err) + ")");
  }
  if (std::rename(tmp.c_str(), RealLocation(path).c_str()) != 0)
  {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw RegistryWriteError(
      "registry " + path + ": cannot put the new file in place (" + std::strerror(err) + ")");
  }
  return head;
}
} // namespace

UpgradeReport Registry::Upgrade(const std::string& path, const std::string& key)
{
  UpgradeReport report;
  OldRows rows;
  {
    Impl old;
    old.SetKey(key);
    old.OpenDatabase(path, false, true);
    const std::string ctx = old.Context();
    const auto objects = SchemaObjects(old.db, ctx);
    if (objects.empty())
      throw RegistryError(path + " is empty: not a MeshMark registry");
    if (SchemaDifference(objects).empty())
      throw RegistryError(
        ctx + " is version " + std::to_string(kSchemaVersion) + " already: nothing to upgrade");
    if (!PlainOldSchema(objects))
      throw RegistryError(ctx + " does not have an older registry's schema (" +
                          SchemaDifference(objects) + "): refusing to read it");
    const std::string claimed = ClaimedVersion(old.db);
    if (claimed != "1" && claimed != "2" && claimed != "3")
      throw RegistryError(ctx + ": bad schema version " + JsonText(nlohmann::json(claimed)));
    report.from_version = claimed[0] - '0';
    const bool macs = HasColumn(old.db, "copies", "mac");
    const bool refs = HasTable(objects, "reference_readings");
    if (report.from_version == 1 && macs)
      throw RegistryError(ctx + " says it is version 1 but its rows carry MACs, which version 1 "
                                "never had: it was edited (a downgrade hides edited rows from "
                                "their MACs); refusing to upgrade it");
    if (report.from_version >= 2 && !macs)
      throw RegistryError(ctx + " says it is version " + claimed +
                          " but its rows carry no MACs: refusing to upgrade it");
    if (report.from_version == 3 && !refs)
      throw RegistryError(ctx + " says it is version 3 but has no reference readings' table");
    rows = ReadOldRows(old.db, macs, refs, ctx);
    const std::size_t n =
      rows.models.size() + rows.licensees.size() + rows.copies.size() + rows.references.size();
    report.rows = n;
    if (report.from_version >= 2)
    {
      // Every row's MAC and the digest of version 2 and 3 (the row count
      // and every MAC in key order), under this key.
      const auto fp = old.Meta("key_fingerprint");
      if (!fp || !MacEqual(*fp, old.fingerprint))
        throw RegistryError("registry " + path + " was made with another key");
      std::string all;
      auto verify = [&](const std::string& table,
                      const std::string& id,
                      const std::vector<std::string>& fields,
                      const std::string& mac)
      {
        if (!MacEqual(mac, old.Mac(RowText(table, fields))))
          throw RegistryError(ctx + " has been modified outside meshmark (table " + table +
                              ", row " + JsonText(nlohmann::json(id)) +
                              "): refusing to upgrade it");
        all += mac;
      };
      for (const auto& m : rows.models)
        verify("models", m.first.name, Fields(m.first), m.second);
      for (const auto& l : rows.licensees)
        verify("licensees", l.first.name, Fields(l.first), l.second);
      for (const auto& c : rows.copies)
        verify("copies", c.first.model + "/" + c.first.licensee, FieldsV3(c.first), c.second);
      for (const auto& r : rows.references)
        verify(
          "reference_readings", r.first.model + "/" + r.first.method, FieldsV3(r.first), r.second);
      const auto digest = old.Meta("digest");
      if (!digest ||
          !MacEqual(*digest, KeyedMac(key, "registry-digest", std::to_string(n) + ":" + all)))
        throw RegistryError(ctx + " has been modified outside meshmark (rows added or removed): "
                                  "refusing to upgrade it");
      report.verified = true;
    }
  }
  report.backup = path + ".v" + std::to_string(report.from_version) + ".bak";
  report.head = Rewrite(path,
    key,
    report.backup,
    [&](Impl& impl, std::int64_t& count, SetSum& sum)
    {
      for (const auto& m : rows.models)
        impl.EnsureModel(m.first, count, sum);
      for (const auto& l : rows.licensees)
        impl.InsertLicensee(l.first, count, sum);
      for (const auto& c : rows.copies)
        impl.InsertCopy(c.first, count, sum);
      for (const auto& r : rows.references)
        impl.InsertReference(r.first, count, sum);
    });
  const std::string counts = std::to_string(rows.models.size()) + " models, " +
                             std::to_string(rows.licensees.size()) + " licensees, " +
                             std::to_string(rows.copies.size()) + " copies, " +
                             std::to_string(rows.references.size()) + " reference readings";
  report.text =
    report.verified
      ? "every row (" + counts +
          ") and the set of rows authenticated under the key before the "
          "upgrade"
      : "none of its rows (" + counts +
          ") could be verified: version 1 registries carry no MACs, so from now on the key "
          "vouches for rows it never saw; compare them (meshmark registry export) with what you "
          "issued before relying on them";
  return report;
}

RegistryHead Registry::Rotate(const std::string& path,
  const std::string& old_key,
  const std::string& new_key)
{
  std::vector<ModelRow> models;
  std::vector<LicenseeRow> licensees;
  std::vector<CopyRow> copies;
  std::vector<ReferenceRow> references;
  std::vector<HeadRow> history;
  std::string created;
  {
    Registry old(path, old_key, false); // every row, the head and the schema checked
    if (MacEqual(old.KeyFingerprint(), meshmark::KeyFingerprint(new_key)))
      throw RegistryError("the new key is the registry's key already");
    models = old.Models();
    licensees = old.Licensees();
    copies = old.Copies();
    references = old.References();
    created = old.P->Meta("created").value_or("");
    Statement s(old.P->db, "SELECT seq, rows, sum, head FROM heads ORDER BY seq", old.P->Context());
    while (s.Step())
      history.push_back({ s.Int(0), s.Int(1), s.Text(2), s.Text(3) });
  }
  const std::string backup = path + ".before-rotation." + std::to_string(history.size()) + ".bak";
  return Rewrite(
    path,
    new_key,
    backup,
    [&](Impl& impl, std::int64_t& rows, SetSum& sum)
    {
      for (const auto& m : models)
        impl.EnsureModel(m, rows, sum);
      for (const auto& l : licensees)
        impl.InsertLicensee(l, rows, sum);
      for (const auto& c : copies)
        impl.InsertCopy(c, rows, sum); // their key fingerprints kept
      for (const auto& r : references)
        impl.InsertReference(r, rows, sum);
    },
    [&](Impl& impl)
    {
      // The old history, signed again under the new key (its digests
      // change), so that the sequence numbers go on.
      impl.Exec("DELETE FROM heads");
      std::string previous;
      for (const auto& h : history)
      {
        SetSum s;
        HeadRow row{ h.seq, 0, s.Hex(), "" };
        row.head = impl.HeadMac(row.seq, row.rows, row.sum, previous);
        Statement ins(
          impl.db, "INSERT INTO heads(seq, rows, sum, head) VALUES(?, ?, ?, ?)", impl.Context());
        ins.Bind(1, row.seq).Bind(2, row.rows).Bind(3, row.sum).Bind(4, row.head).Step();
        previous = row.head;
      }
      if (!created.empty())
        impl.SetMeta("created", created);
      impl.SetMeta("rotated_at", std::to_string(history.size() + 1));
    });
}
} // namespace meshmark
